#!/usr/bin/env python3
"""rostest of the experiment's core mode (sca_experiment --cores; docs/experiment.md), node of
core_experiment.test.

sca_experiment runs the cases on the nodelets' cores in closed loop in its own process. Checked
through what it prints and writes, as a user reads them:
- the scripted cases (config/demo_cases.yaml) behave as each expects: the Fig. 6 crossing
  reached without walking, the Fig. 5(b) and Fig. 7 targets inside the body held back and walked
  to, the target beyond reach walked to; exit status 0, no red-zone entry;
- the external obstacle case (obstacle_on_path: a sphere on the Fig. 6 crossing's straight
  path) is reached with the hand kept out of the sphere's red zone (the CSV's
  min_obstacle_distance_m), the cases without obstacles report none;
- with --no-avoidance the same cases show what the avoidance does: the Fig. 6 crossing passes
  deeper into the yellow zone, the Fig. 5(b) target is reached through it, standing, and the
  hand goes through the sphere;
- seeded random targets give the one-line summary (counts that add up, a CSV row per
  target), and the box they come from makes the humanoid both reach and walk;
- --time-limit replaces config/experiment.yaml's: with 1 s the Fig. 5(b) target, which settles
  after many seconds, fails for not settling;
- --no-avoidance without --cores is refused (the pipeline's switch is a launch argument);
- --trace writes the run of a case as rows every trace_period that agree with its CSV row (the
  last row is the sample that finished it, observe_time after it settled), and is refused
  without --cores.
"""
import csv
import math
import os
import re
import subprocess
import tempfile
import unittest

import rostest
import yaml

PKG = "self_collision_avoidance"
SOURCE = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
CASES = os.path.join(SOURCE, "config", "demo_cases.yaml")
SUMMARY = re.compile(r"targets: (\d+) reached: (\d+) walked: (\d+) interval: (\d+) out_of_reach: (\d+) "
                     r"failed: (\d+) red_zone_entries: (\d+) min_distance_mm: (-?[\d.]+)$")
RANDOM_TARGETS = 20
ROBOT = os.path.join(SOURCE, "config", "humanoid.yaml")


def one_case_file(name):
    """A temporary cases file with the case `name` of config/demo_cases.yaml alone (remove it)."""
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        with open(CASES) as cases:
            yaml.safe_dump({"cases": [c for c in yaml.safe_load(cases)["cases"] if c["name"] == name]}, f)
        return f.name


def run(*args):
    """sca_experiment with `args` and a CSV: (exit status, summary fields, CSV rows by name, output)."""
    with tempfile.NamedTemporaryFile(suffix=".csv", delete=False) as f:
        path = f.name
    try:
        p = subprocess.run(["rosrun", PKG, "sca_experiment", "__name:=sca_experiment", "--csv", path] + list(args),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=240)
        lines = p.stdout.strip().splitlines()
        match = SUMMARY.match(lines[-1]) if lines else None
        fields = None
        if match:
            keys = ["targets", "reached", "walked", "interval", "out_of_reach", "failed", "red_zone_entries"]
            fields = dict(zip(keys, (int(v) for v in match.groups()[:7])))
            fields["min_distance_mm"] = float(match.group(8))
        rows = {}
        if os.path.getsize(path) > 0:
            with open(path) as f:
                rows = {r["name"]: r for r in csv.DictReader(f)}
        return p.returncode, fields, rows, p.stdout
    finally:
        os.remove(path)


class CoreExperimentTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(CASES) as f:
            cls.expect = {c["name"]: c["expect"] for c in yaml.safe_load(f)["cases"]}
        cls.on = run("--cores", "--n", "0", "--cases", CASES, "--label", "avoidance=true")
        cls.off = run("--cores", "--no-avoidance", "--n", "0", "--cases", CASES, "--label", "avoidance=false")

    def test_scripted_cases_behave_as_the_paper_shows(self):
        status, fields, rows, output = self.on
        self.assertEqual(status, 0, output)
        self.assertIsNotNone(fields, output)
        self.assertEqual(fields["targets"], len(self.expect))
        self.assertEqual(fields["failed"], 0)
        self.assertEqual(fields["red_zone_entries"], 0)
        self.assertEqual(sorted(rows), sorted(self.expect))
        for name, row in rows.items():
            self.assertIn(row["outcome"], self.expect[name], name)
            self.assertEqual(row["red_zone"], "0", name)

    def test_without_avoidance_the_arm_goes_through_the_yellow_zone(self):
        status, fields, rows, output = self.off
        self.assertIsNotNone(fields, output)
        on_rows = self.on[2]
        crossing, inside = "fig6_crossing", "fig5b_inside_yellow"
        self.assertLess(float(rows[crossing]["min_distance_m"]), float(on_rows[crossing]["min_distance_m"]))
        self.assertEqual(on_rows[inside]["outcome"], "walked")
        self.assertEqual(rows[inside]["outcome"], "reached", output)

    def test_obstacle_case_goes_around_the_sphere(self):
        with open(ROBOT) as f:
            robot = yaml.safe_load(f)
        red = (robot.get("obstacles", {}).get("zones") or robot["zones"])["red"]
        with open(CASES) as f:
            with_obstacles = {c["name"] for c in yaml.safe_load(f)["cases"] if c.get("obstacles")}
        self.assertIn("obstacle_on_path", with_obstacles)
        on, off = self.on[2], self.off[2]
        for name, row in on.items():
            if name in with_obstacles:
                self.assertIn(row["outcome"], self.expect[name], name)
                self.assertGreater(float(row["min_obstacle_distance_m"]), red, name)
            else:
                self.assertEqual(float(row["min_obstacle_distance_m"]), math.inf, name)
        # Without the avoidance the hand takes the straight path, through the sphere.
        self.assertLess(float(off["obstacle_on_path"]["min_obstacle_distance_m"]), 0.0)
        self.assertEqual(off["obstacle_on_path"]["red_zone"], "1")

    def test_random_targets_summary(self):
        status, fields, rows, output = run("--cores", "--n", str(RANDOM_TARGETS), "--seed", "1")
        self.assertIsNotNone(fields, output)
        self.assertEqual(fields["targets"], RANDOM_TARGETS)
        self.assertEqual(sum(fields[k] for k in ["reached", "walked", "interval", "out_of_reach", "failed"]),
                         RANDOM_TARGETS)
        self.assertEqual(len(rows), RANDOM_TARGETS)
        self.assertGreater(fields["reached"], 0)
        self.assertGreater(fields["walked"], 0)
        self.assertEqual(status == 0, fields["failed"] == 0, output)

    def test_time_limit_option(self):
        inside = "fig5b_inside_yellow"
        self.assertGreater(float(self.on[2][inside]["settle_time_s"]), 1.0)
        path = one_case_file(inside)
        try:
            status, fields, rows, output = run("--cores", "--n", "0", "--cases", path, "--time-limit", "1")
        finally:
            os.remove(path)
        self.assertNotEqual(status, 0, output)
        self.assertEqual(rows[inside]["outcome"], "failed", output)
        self.assertEqual(rows[inside]["reason"], "no settling within the time limit")
        status, fields, rows, output = run("--cores", "--n", "0", "--time-limit", "0")
        self.assertEqual(status, 2, output)

    def test_trace_option(self):
        inside = "fig5b_inside_yellow"
        path = one_case_file(inside)
        with tempfile.NamedTemporaryFile(suffix=".csv", delete=False) as f:
            trace_path = f.name
        try:
            status, fields, rows, output = run("--cores", "--n", "0", "--cases", path, "--trace", trace_path)
            with open(trace_path) as f:
                trace = list(csv.DictReader(f))
        finally:
            os.remove(path)
            os.remove(trace_path)
        self.assertEqual(status, 0, output)
        row = rows[inside]
        self.assertEqual(row["outcome"], "walked")
        self.assertEqual({r["name"] for r in trace}, {inside})
        with open(os.path.join(SOURCE, "config", "experiment.yaml")) as f:
            period = yaml.safe_load(f)["trace_period"]
        times = [float(r["time_s"]) for r in trace]
        steps = [b - a for a, b in zip(times, times[1:])]
        self.assertGreater(len(steps), 10)
        for step in steps[:-1]:  # the last row is the finishing sample, at any time after the one before
            self.assertAlmostEqual(step, period, delta=1e-6)
        self.assertGreater(steps[-1], 0.0)
        with open(os.path.join(SOURCE, "config", "experiment.yaml")) as f:
            judge = yaml.safe_load(f)["target_run"]
        self.assertAlmostEqual(times[-1] - times[0], float(row["settle_time_s"]) + judge["observe_time"], delta=period)
        last = trace[-1]
        # At rest while observed: it moved less than a settled run may.
        self.assertAlmostEqual(float(last["error_m"]), float(row["error_m"]),
                               delta=judge["settle_speed"] * judge["settle_window"])
        # Held back on the way: the interval was open inside the yellow zone before the walk.
        self.assertTrue(any(r["interval_active"] == "1" and r["zone"] == "yellow" for r in trace))
        self.assertGreater(float(last["base_x"]) ** 2 + float(last["base_y"]) ** 2, 0.02 ** 2)
        # The run's minimum is over every cycle, the trace's over its rows.
        self.assertGreaterEqual(min(float(r["min_distance_m"]) for r in trace), float(row["min_distance_m"]) - 1e-6)
        status, fields, rows, output = run("--n", "0", "--cases", CASES, "--trace", "/tmp/unused_trace.csv")
        self.assertNotEqual(status, 0)
        self.assertIn("--trace needs --cores", output)

    def test_no_avoidance_needs_the_cores(self):
        status, fields, rows, output = run("--no-avoidance", "--n", "1")
        self.assertNotEqual(status, 0)
        self.assertIn("--no-avoidance needs --cores", output)


if __name__ == "__main__":
    rostest.rosrun(PKG, "core_experiment", CoreExperimentTest)
