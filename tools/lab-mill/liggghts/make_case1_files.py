#!/usr/bin/env python3
"""Files for running lab-mill case 1 in LIGGGHTS with millsim's own geometry and start.

Reads the liner that millsim builds for scenarios/lab-mill/case1.yaml (binary STL from
`millsim mesh`, the liner's frame = the lab frame at t = 0) and the balls' start (sphere_csv at
t = 0: the mill builder's lattice with its seeded jitter), and writes into OUTDIR:
  liner.stl           the liner as ASCII STL (LIGGGHTS reads ASCII)
  cap0.stl, cap1.stl  the end walls at y = 0 and y = 0.4 as flat 48-gon discs of inradius
                      0.419 m (> the 0.4 m shell), normals into the mill (LIGGGHTS's planes cannot
                      turn; millsim's end walls are planes turning with the mill)
  balls.data          the balls as a LIGGGHTS data file
  params.txt          cn (N s/m) from the restitution e (default 0.8, case 1's) with m_eff = half a
                      ball's mass, as millsim's linear_spring_slider_damper does by default, and the rpm
Usage: make_case1_files.py LINER_STL SPHERES_CSV SUMMARY_JSON OUTDIR [RESTITUTION]
"""
import csv
import json
import math
import os
import struct
import sys

# the peers' mesh script (tools/peers, a copy of ../shared/peers) writes ASCII STL and end-wall discs
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "peers"))
import make_mesh  # noqa: E402

DENSITY = 7640.0
KN = 1.0e5
DEFAULT_RESTITUTION = 0.8
make_mesh.CAP_R = 0.42  # its discs reach 0.4 m; the lab shell is 0.4 m


def read_binary_stl(path):
    data = open(path, "rb").read()
    count = struct.unpack("<I", data[80:84])[0]
    triangles = []
    for k in range(count):
        values = struct.unpack("<12f", data[84 + 50 * k:84 + 50 * k + 48])
        triangles.append([values[3 + 3 * v:6 + 3 * v] for v in range(3)])
    return triangles


def main():
    liner_stl, spheres_csv, summary_json, outdir = sys.argv[1:5]
    restitution = float(sys.argv[5]) if len(sys.argv) > 5 else DEFAULT_RESTITUTION
    os.makedirs(outdir, exist_ok=True)
    make_mesh.write_stl(os.path.join(outdir, "liner.stl"), "liner", read_binary_stl(liner_stl))
    make_mesh.write_stl(os.path.join(outdir, "cap0.stl"), "cap0", make_mesh.cap(0.0, +1))
    make_mesh.write_stl(os.path.join(outdir, "cap1.stl"), "cap1", make_mesh.cap(0.4, -1))
    balls = list(csv.DictReader(open(spheres_csv)))
    radius = float(balls[0]["radius_m"])
    with open(os.path.join(outdir, "balls.data"), "w") as f:
        f.write("LIGGGHTS data file: lab-mill case 1 start from millsim (%d balls)\n\n" % len(balls))
        f.write("%d atoms\n1 atom types\n\n" % len(balls))
        f.write("-0.43 0.43 xlo xhi\n-0.01 0.41 ylo yhi\n-0.43 0.43 zlo zhi\n\nAtoms\n\n")
        for k, b in enumerate(balls, start=1):
            f.write("%d 1 %.9g %.9g %s %s %s\n" % (k, 2 * radius, DENSITY, b["x_m"], b["y_m"], b["z_m"]))
    mass = DENSITY * 4.0 / 3.0 * math.pi * radius ** 3
    log_e = math.log(restitution)
    cn = -2.0 * log_e * math.sqrt(0.5 * mass * KN) / math.sqrt(math.pi ** 2 + log_e ** 2)
    rpm = json.load(open(summary_json))["derived"]["liner.rpm"]
    with open(os.path.join(outdir, "params.txt"), "w") as f:
        f.write("%.10g %.10g\n" % (cn, rpm))
    print("e = %g: cn = %.6g N s/m, rpm = %.6g, %d balls, files in %s" % (restitution, cn, rpm, len(balls), outdir))


if __name__ == "__main__":
    main()
