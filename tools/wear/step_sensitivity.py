#!/usr/bin/python3
"""RMS and max difference between a study with 2K at 2383 + d hours and one with K at 2383 + 2d
hours (their profiles/profile_<h>h.csv), for every output of the 2K study that has a partner.

Usage: /usr/bin/python3 tools/wear/step_sensitivity.py K_STUDY_DIR TWO_K_STUDY_DIR [START_HOURS]
"""
import csv
import math
import re
import sys
from pathlib import Path


def profile(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    return [float(r["z_mm"]) for r in rows]


def main():
    k_dir, two_k_dir = Path(sys.argv[1]), Path(sys.argv[2])
    start = float(sys.argv[3]) if len(sys.argv) > 3 else 2383.0
    k_profiles = {float(re.search(r"_([0-9.]+)h\.csv$", p.name).group(1)): p for p in (k_dir / "profiles").glob("profile_*h.csv")}
    print("2K hours, K hours, RMS (mm), max (mm), loss of the K profile since the start (mm, mean)")
    for path in sorted((two_k_dir / "profiles").glob("profile_*h.csv"), key=lambda p: float(re.search(r"_([0-9.]+)h", p.name).group(1))):
        h = float(re.search(r"_([0-9.]+)h\.csv$", path.name).group(1))
        partner = start + 2 * (h - start)
        if h == start or partner not in k_profiles:
            continue
        a, b, z0 = profile(path), profile(k_profiles[partner]), profile(k_profiles[start])
        d = [x - y for x, y in zip(a, b)]
        rms = math.sqrt(sum(x * x for x in d) / len(d))
        loss = sum(x - y for x, y in zip(z0, b)) / len(b)
        print(f"{h:g}, {partner:g}, {rms:.3f}, {max(abs(x) for x in d):.3f}, {loss:.2f}")


if __name__ == "__main__":
    main()
