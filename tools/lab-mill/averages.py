#!/usr/bin/env python3
"""Window averages of a run's power terms and centre of gravity, with standard errors.

Usage: python3 tools/lab-mill/averages.py RUN_DIR [START END]   (default window 2.5-5 s, SPEC 3)

Reads RUN_DIR/energy.csv (energy_csv) and RUN_DIR/centre_of_gravity.csv. Each power term is the
mean of the interval averages (the *_avg_W columns) whose intervals lie in the window, so the
mean is the window's energy over its duration; standard errors are batch means (10 consecutive
batches), which allow for the correlation of neighbouring samples. Prints a table and one JSON
line. A stand-in for the coming `millsim report` (steady-state detection, density plots)."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from window_stats import mean_and_error, window_rows  # noqa: E402


def main():
    run = sys.argv[1]
    start = float(sys.argv[2]) if len(sys.argv) > 2 else 2.5
    end = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
    rows = window_rows(os.path.join(run, "energy.csv"), start, end)
    if not rows:
        sys.exit(f"no samples of {run}/energy.csv in {start}-{end} s")
    result = {"run": run, "window_s": [start, end], "samples": len(rows)}
    print(f"{run}: {len(rows)} samples in {start}-{end} s")
    terms = [("rotation (drive)", "drive_avg_W"), ("normal damping", "normal_avg_W"),
             ("tangential", "tangential_avg_W"), ("sliding", "sliding_avg_W"), ("clamp loss", "clamp_avg_W"),
             ("dissipation", "dissipation_avg_W"), ("artificial", "artificial_avg_W")]
    for label, column in terms:
        mean, error = mean_and_error([float(r[column]) for r in rows])
        result[column] = [mean, error]
        print(f"  {label:18s} {mean:10.1f} +- {error:6.1f} W")
    drive = result["drive_avg_W"][0]
    result["artificial_pct"] = 100 * result["artificial_avg_W"][0] / drive
    dissipation = result["dissipation_avg_W"][0]
    for column in ("normal_avg_W", "tangential_avg_W", "sliding_avg_W", "clamp_avg_W"):
        result[column.replace("_avg_W", "_share_pct")] = 100 * result[column][0] / dissipation
    print(f"  artificial power {result['artificial_pct']:+.2f} % of the rotation power; shares of the dissipation: "
          f"normal {result['normal_share_pct']:.1f} %, tangential {result['tangential_share_pct']:.1f} %, "
          f"sliding {result['sliding_share_pct']:.1f} %, clamp {result['clamp_share_pct']:.1f} %")
    cog = os.path.join(run, "centre_of_gravity.csv")
    if os.path.exists(cog):
        crows = window_rows(cog, start, end)
        for axis in ("x_m", "z_m"):
            mean, error = mean_and_error([float(r[axis]) for r in crows])
            result["cog_" + axis] = [mean, error]
            print(f"  centre of gravity {axis[0]} {1000 * mean:8.2f} +- {1000 * error:5.2f} mm")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
