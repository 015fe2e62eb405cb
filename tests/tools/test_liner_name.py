#!/usr/bin/env python3
"""tools/lab-mill/liner_name.py: the liner profile a mill scenario names, read from its YAML (a
comment or another key that mentions a liner file does not count), as written or as a path; none
for a smooth shell; and every lab-mill scenario's answer is a file that exists."""
import glob
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TOOL = os.path.join(ROOT, "tools", "lab-mill", "liner_name.py")
sys.path.insert(0, os.path.dirname(TOOL))
import liner_name  # noqa: E402

SCENARIO = """# an earlier version ran on liners/old_stand_in.csv
scenario: x
description: was liners/another.csv
bodies:
  - type: spheres
    name: extra
  - type: mill
    name: liner
    liner: {profile: liners/wanted.csv, plates: 40}
"""


class LinerName(unittest.TestCase):
    def write(self, text):
        folder = tempfile.mkdtemp()
        path = os.path.join(folder, "s.yaml")
        with open(path, "w") as f:
            f.write(text)
        return folder, path

    def test_the_mill_bodys_profile_not_a_comment_or_another_key(self):
        folder, path = self.write(SCENARIO)
        self.assertEqual(liner_name.liner_profile(path), "liners/wanted.csv")
        out = subprocess.run([sys.executable, TOOL, path], capture_output=True, text=True, check=True).stdout
        self.assertEqual(out, "liners/wanted.csv\n")
        out = subprocess.run([sys.executable, TOOL, "--file", path], capture_output=True, text=True, check=True).stdout
        self.assertEqual(out, os.path.join(folder, "liners/wanted.csv") + "\n")

    def test_a_smooth_shell_names_none(self):
        _, path = self.write("bodies:\n  - {type: mill, name: drum, shell_diameter: 0.8}\n")
        self.assertIsNone(liner_name.liner_profile(path))
        out = subprocess.run([sys.executable, TOOL, path], capture_output=True, text=True, check=True).stdout
        self.assertEqual(out, "")

    def test_every_lab_scenario_names_a_file_that_exists(self):
        scenarios = glob.glob(os.path.join(ROOT, "scenarios", "lab-mill", "case*.yaml"))
        self.assertGreater(len(scenarios), 5)
        for scenario in scenarios:
            profile = liner_name.liner_profile(scenario)
            if profile is not None:
                self.assertTrue(os.path.isfile(os.path.join(os.path.dirname(scenario), profile)), scenario)


if __name__ == "__main__":
    unittest.main()
