#!/usr/bin/python3
"""The liner profile a mill scenario names: the `profile` of its mill body's `liner` block as
written (e.g. liners/perfecto_abab_v2.csv), or nothing for a mill without a profile liner (a
smooth shell). Reads a scenario file or a run's scenario.resolved.yaml (YAML, not text: a comment
or another key that mentions a liner file does not count). One reader for the lab-mill tools
(study.sh, write_study.py, liggghts/run-case1.sh, tools/bench/common.sh), so that they cannot
disagree about which stand-in a run was made on.

Usage: /usr/bin/python3 tools/lab-mill/liner_name.py FILE          # prints the profile as written
       /usr/bin/python3 tools/lab-mill/liner_name.py --file FILE   # the profile's path (FILE's folder joined)
"""
import os
import sys

import yaml


def liner_profile(scenario_file):
    """The profile the first mill body's liner names, as written, or None."""
    with open(scenario_file) as f:
        root = yaml.safe_load(f) or {}
    for body in root.get("bodies") or []:
        if isinstance(body, dict) and body.get("type") == "mill":
            liner = body.get("liner")
            return liner.get("profile") if isinstance(liner, dict) else None
    return None


def main(argv):
    as_file = len(argv) == 3 and argv[1] == "--file"
    if len(argv) != 2 and not as_file:
        sys.exit(__doc__)
    scenario = argv[-1]
    profile = liner_profile(scenario)
    if profile is None:
        return
    print(os.path.join(os.path.dirname(scenario), profile) if as_file else profile)


if __name__ == "__main__":
    main(sys.argv)
