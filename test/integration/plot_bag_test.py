#!/usr/bin/env python3
"""rostest of scripts/plot_bag on a bag this test records: with the pipeline running
(plot_bag.test), launch/include/record.launch records while the left hand does the paper's
Fig. 6 crossing (config/demo_cases.yaml, fig6_crossing); then scripts/plot_bag turns the bag into
a PNG. Checks: the tool exits 0 and prints the PNG, which is a real image (not blank); the figure
has the three panels of Fig. 6 (distance of the closest pairs with the zone thresholds, virtual
force, hand position against the task-interval bounds), each with data read from the bag; the
figure of Fig. 7 has the hand's distance to its target and the base's walk (none: the crossing
is reached without walking); a bag without obstacles gives no obstacles.png.
Robot-obstacle pairs (external obstacles): on a bag written by the test (self_distance with
and without an obstacle pair), plot_bag --config writes obstacles.png, whose panel has the
obstacle distance where the obstacle was out and the obstacle zones of the robot YAML
(obstacles.zones), even without an effector target in the bag.
The bags and the PNGs stay in ROS_HOME/test_artifacts/plot_bag (path printed)."""
import glob
import importlib.machinery
import importlib.util
import math
import os
import shutil
import subprocess
import sys
import time
import unittest

import rosbag
import rospy
import rostest
import yaml
from self_collision_avoidance.msg import SelfDistance

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_test_helpers as helpers  # noqa: E402

STARTUP_TIMEOUT = 60.0  # s
REACH_TOLERANCE = 0.01  # m: the hand is at its via point / target
REACH_TIMEOUT = 30.0  # s per point, generous (real time on a shared machine)
MIN_SAMPLES = 50  # per series: a few seconds of a pipeline running at hundreds of Hz
MIN_COLOURS = 16  # distinct colours of the PNG: lines, labels, legend (a blank image has 1)


def load_plot_bag():
    """scripts/plot_bag as a module (it has no .py suffix)."""
    path = helpers.package_path("scripts", "plot_bag")
    loader = importlib.machinery.SourceFileLoader("plot_bag", path)
    spec = importlib.util.spec_from_loader("plot_bag", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def finite(values):
    return [v for v in values if math.isfinite(v)]


class PlotBagTest(unittest.TestCase):
    def test_plot_of_a_recorded_bag(self):
        helpers.wait_for_pipeline(STARTUP_TIMEOUT)
        out = helpers.artifact_dir("plot_bag")
        for old in glob.glob(os.path.join(out, "*")):  # the artefacts of an earlier run
            os.remove(old) if os.path.isfile(old) else shutil.rmtree(old)
        recorder = helpers.roslaunch_include("record", [f"record_dir:={out}"], log=os.path.join(out, "record.log"))
        end = time.monotonic() + STARTUP_TIMEOUT
        while not glob.glob(os.path.join(out, "sca_*.bag.active")) and time.monotonic() < end:
            self.assertTrue(recorder.alive(), "the recorder died: see " + os.path.join(out, "record.log"))
            time.sleep(0.2)
        time.sleep(1.0)  # let the recorder subscribe to everything

        targets = helpers.Targets()
        left = helpers.demo_case("fig6_crossing")["effector"]
        final = helpers.run_case(targets, "fig6_crossing", REACH_TOLERANCE, REACH_TIMEOUT)
        time.sleep(1.0)
        recorder.stop()
        bags = glob.glob(os.path.join(out, "sca_*.bag"))
        self.assertEqual(len(bags), 1, f"expected one closed bag in {out}, found {bags}")
        bag = bags[0]
        print(f"[ plot_bag ] bag {bag} ({os.path.getsize(bag)} bytes); hand {final:.4f} m from the target")
        self.assertLess(final, REACH_TOLERANCE, "the hand did not reach the Fig. 6 target")

        # The command-line tool, as the README shows it.
        zones = ",".join(str(z) for z in helpers.zones())
        run = subprocess.run([helpers.package_path("scripts", "plot_bag"), bag, "--out", out, "--zones", zones],
                             capture_output=True, text=True, timeout=300)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        pngs = [line.strip() for line in run.stdout.splitlines() if line.strip().endswith(".png")]
        self.assertIn(os.path.join(out, f"{left}_fig6.png"), pngs, run.stdout)
        self.assertIn(os.path.join(out, f"{left}_fig7.png"), pngs, run.stdout)
        self.assertNotIn(os.path.join(out, "obstacles.png"), pngs, "a bag without obstacles")
        for png in pngs:
            print(f"[ plot_bag ] PNG {png}")
            from PIL import Image

            with Image.open(png) as image:
                self.assertEqual(image.format, "PNG")
                colours = image.convert("RGB").getcolors(maxcolors=1 << 24)
                self.assertGreaterEqual(len(colours), MIN_COLOURS, f"{png} looks blank")

        # The figure itself: three panels, each drawn from the bag.
        plot_bag = load_plot_bag()
        data, tf_buffer, root = plot_bag.read_bag(bag, "")
        frame = helpers.effector_frames()[left]
        fig = plot_bag.make_figure(data, tf_buffer, root, left, frame, None, helpers.zones(), "test")
        axes = fig.axes
        self.assertEqual(len(axes), 3, "expected the three panels of Fig. 6")
        top, mid, bottom = axes
        labels = {line.get_label(): line for line in top.get_lines()}
        self.assertIn("minimum", labels)
        self.assertGreaterEqual(len(finite(labels["minimum"].get_ydata())), MIN_SAMPLES)
        for zone in ("warning zone", "yellow zone", "red zone"):
            self.assertIn(zone, labels, "zone thresholds drawn on the distance panel")
        forces = {line.get_label(): line for line in mid.get_lines()}
        self.assertIn("|f|", forces)
        force = finite(forces["|f|"].get_ydata())
        self.assertGreaterEqual(len(force), MIN_SAMPLES)
        # The crossing enters the yellow zone: the avoidance pushed (Fig. 6 centre).
        self.assertGreater(max(force), 0.0, "no virtual force over the Fig. 6 crossing")
        lines = {line.get_label(): line for line in bottom.get_lines()}
        position = [line for label, line in lines.items() if label.startswith(frame)]
        self.assertEqual(len(position), 1, list(lines))
        self.assertGreaterEqual(len(finite(position[0].get_ydata())), MIN_SAMPLES, "no hand position from tf")
        self.assertIn("task interval", lines)
        self.assertIn("target", lines)

        walk = plot_bag.make_walk_figure(data, tf_buffer, root, left, frame, plot_bag.DEFAULT_BASE, "test")
        self.assertEqual(len(walk.axes), 2, "expected the two panels of Fig. 7")
        error_panel, walk_panel = walk.axes
        errors = {line.get_label(): line for line in error_panel.get_lines()}
        error = finite(errors["distance to the target"].get_ydata())
        self.assertGreaterEqual(len(error), MIN_SAMPLES)
        self.assertLess(error[-1], 1000 * REACH_TOLERANCE, "the plotted distance ends at the target")
        walked = finite(walk_panel.get_lines()[0].get_ydata())
        self.assertGreaterEqual(len(walked), MIN_SAMPLES, "no base position from tf")
        self.assertLess(max(walked), 0.02, "the Fig. 6 crossing walked")

    def test_plot_of_the_obstacle_distance(self):
        out = os.path.join(helpers.artifact_dir("plot_bag"), "obstacles")
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        bag_path = os.path.join(out, "obstacles.bag")
        # 2 s at 100 Hz: no obstacle, then the hand approaching a sphere, then none again.
        samples, with_obstacle = 200, range(50, 150)
        with rosbag.Bag(bag_path, "w") as bag:
            for k in range(samples):
                msg = SelfDistance()
                msg.header.stamp = rospy.Time.from_sec(10.0 + 0.01 * k)
                msg.header.frame_id = "odom"
                msg.min_distance = 0.08
                msg.min_link_a, msg.min_link_b = "l_hand", "l_thigh"
                msg.obstacle_minimum.distance = math.inf
                if k in with_obstacle:
                    msg.obstacle_minimum.link_a, msg.obstacle_minimum.link_b = "l_hand", "ball"
                    msg.obstacle_minimum.obstacle = True
                    msg.obstacle_minimum.distance = 0.12 - 0.001 * (k - with_obstacle[0])
                bag.write("/self_distance", msg, msg.header.stamp)
        config = helpers.package_path("config", "humanoid.yaml")
        run = subprocess.run([helpers.package_path("scripts", "plot_bag"), bag_path, "--out", out, "--config", config],
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        self.assertIn(os.path.join(out, "obstacles.png"), run.stdout.split())
        plot_bag = load_plot_bag()
        data, _, _ = plot_bag.read_bag(bag_path, "")
        with open(config) as f:
            robot = yaml.safe_load(f)
        z = robot.get("obstacles", {}).get("zones") or robot["zones"]
        zones = (z["warning"], z["yellow"], z["red"])
        fig = plot_bag.make_obstacle_figure(data, zones, "test")
        lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
        ball = [line for label, line in lines.items() if label.startswith("ball")]
        self.assertEqual(len(ball), 1, list(lines))
        self.assertEqual(len(finite(ball[0].get_ydata())), len(with_obstacle))
        self.assertAlmostEqual(min(finite(ball[0].get_ydata())), 1000 * (0.12 - 0.001 * (len(with_obstacle) - 1)))
        for name, value in zip(("warning", "yellow", "red"), zones):
            self.assertIn(f"obstacle {name} zone", lines)
            self.assertAlmostEqual(lines[f"obstacle {name} zone"].get_ydata()[0], 1000 * value)
        spans = plot_bag.obstacle_spans(data)
        self.assertEqual(len(spans), 1, spans)
        self.assertAlmostEqual(spans[0][0], 10.0 + 0.01 * with_obstacle[0], places=6)
        self.assertAlmostEqual(spans[0][1], 10.0 + 0.01 * with_obstacle[-1], places=6)


if __name__ == "__main__":
    rospy.init_node("plot_bag_test")
    rostest.rosrun(helpers.PKG, "plot_bag", PlotBagTest)
