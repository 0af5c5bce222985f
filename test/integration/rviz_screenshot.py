#!/usr/bin/env python3
"""rostest: the shipped rviz config (rviz/sca.rviz, started by launch/include/rviz.launch
with the hand-target interactive markers) rendered on a virtual display (Xvfb, software OpenGL)
next to the running pipeline (rviz_screenshot.test) while a hand target moves (the paper's
Fig. 5b case of config/demo_cases.yaml: a target inside the yellow zone; with the private
parameter `~case` set to `hands_together`, for a robot the demo cases were not written for
(rviz_screenshot_g1.test): the first effector's target at the second effector). A screenshot of the
display must show the scene, not an empty or uniform view:
  - the 3D view: the pixels of the rviz background colour (Global Options of sca.rviz) span the
    view, and neither fill it nor are missing;
  - the robot: a solid (not line-thin) region of the pale shades of the robot model (white and
    grey, seen through the zone capsules);
  - the zone markers: the green of the free zone (self distance, namespace fine) and the warm
    colours of the warning/yellow zone and the targets.
The robot is checked at its rest posture, before the target moves (the view is then the same in
every run; the hand reaching the target may make the robot walk and turn), the warm markers once
the hand is at the target. Screenshots are taken until they show what is checked (rviz starts
slowly on a loaded machine) or the time is up; the last of each stays in
ROS_HOME/test_artifacts/rviz/ as sca_rviz_rest.png and sca_rviz.png (paths printed)."""
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import yaml
from PIL import Image, ImageGrab

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_test_helpers as helpers  # noqa: E402

STARTUP_TIMEOUT = 60.0  # s, the pipeline
RENDER_TIMEOUT = 180.0  # s, rviz up and the scene complete (software rendering on a shared machine)
SCREEN = (1280, 900)  # px, larger than the window of sca.rviz
REACH_TOLERANCE = 0.01  # m
REACH_TIMEOUT = 30.0  # s
# Shares of the 3D view (pixels): what an empty or a uniform view cannot have.
MIN_BACKGROUND = 0.2  # the view is there (the rest of the screen is Qt panels and black)
MAX_BACKGROUND = 0.995  # ... and something is drawn on it
MIN_ROBOT = 0.002  # solid grey region of the robot model
MIN_GREEN = 0.002  # free-zone markers
MIN_WARM = 0.0005  # warning / yellow zone markers and the target spheres
# A pixel of the robot seen through a capsule: its darkest channel at least this (0-255) and its
# saturation at most this. Set from renders of sca.rviz with the Robot display on and off: with it
# off no pixel of the view passes; the capsules' own highlights alone would not reach MIN_ROBOT.
PALE_MIN_CHANNEL = 60
PALE_MAX_SATURATION = 0.5


def background_colour():
    with open(helpers.package_path("rviz", "sca.rviz")) as f:
        config = yaml.safe_load(f)
    return tuple(int(v) for v in config["Visualization Manager"]["Global Options"]["Background Color"].split(";"))


def erode(mask, steps):
    """Binary erosion with a 3x3 cross, `steps` times: removes lines thinner than 2*steps+1 px."""
    for _ in range(steps):
        m = mask.copy()
        m[1:, :] &= mask[:-1, :]
        m[:-1, :] &= mask[1:, :]
        m[:, 1:] &= mask[:, :-1]
        m[:, :-1] &= mask[:, 1:]
        m[0, :] = m[-1, :] = m[:, 0] = m[:, -1] = False
        mask = m
    return mask


def analyse(rgb, background):
    """Shares of the 3D view's pixels by class; {} when no 3D view is found."""
    bg = np.all(rgb == np.array(background, dtype=rgb.dtype), axis=2)
    if bg.sum() == 0:
        return {}
    rows, cols = np.nonzero(bg)
    view = rgb[rows.min():rows.max() + 1, cols.min():cols.max() + 1].astype(float)
    bg = bg[rows.min():rows.max() + 1, cols.min():cols.max() + 1]
    area = float(bg.size)
    hi, lo = view.max(axis=2), view.min(axis=2)
    chroma = hi - lo
    sat = np.where(hi > 0, chroma / np.maximum(hi, 1.0), 0.0)
    r, g, b = view[..., 0], view[..., 1], view[..., 2]
    # Hue in degrees (0 red, 60 yellow, 120 green).
    safe = np.maximum(chroma, 1e-6)
    hue = np.where(hi == r, (60.0 * (g - b) / safe) % 360.0,
                   np.where(hi == g, 60.0 * (b - r) / safe + 120.0, 60.0 * (r - g) / safe + 240.0))
    coloured = (sat > 0.4) & (hi > 60)
    green = coloured & (hue > 80) & (hue < 160)
    warm = coloured & ((hue < 70) | (hue > 340)) & (hi > 100)
    # The robot model (white and grey, alpha 0.45) is mostly seen through the semi-transparent
    # zone capsules: pale pixels (every channel bright, little saturation) that neither the
    # capsules over the background nor the saturated target and control markers give; the grid's
    # lines and the text labels are as pale but thin, which the erosion removes.
    pale = ~bg & (lo >= PALE_MIN_CHANNEL) & (sat < PALE_MAX_SATURATION)
    robot = erode(pale, 2)
    return {"view_px": int(area), "background": bg.sum() / area, "robot": robot.sum() / area,
            "green": green.sum() / area, "warm": warm.sum() / area}


def complete(stats, robot, warm):
    """The view is there with its green markers, and the robot and the warm markers if asked for."""
    return (bool(stats) and MIN_BACKGROUND <= stats["background"] <= MAX_BACKGROUND
            and stats["green"] >= MIN_GREEN and (not robot or stats["robot"] >= MIN_ROBOT)
            and (not warm or stats["warm"] >= MIN_WARM))


class RvizScreenshotTest(unittest.TestCase):
    def screenshot(self, rviz, display, background, png, done):
        """Screenshots into png until done(stats) or RENDER_TIMEOUT; the last stats."""
        stats = {}
        end = time.monotonic() + RENDER_TIMEOUT
        while time.monotonic() < end and not rospy.is_shutdown():
            self.assertTrue(rviz.alive(), "rviz.launch stopped: see its log beside " + png)
            shot = ImageGrab.grab(xdisplay=display).convert("RGB")
            stats = analyse(np.asarray(shot), background)
            shot.save(png)
            if done(stats):
                break
            time.sleep(2.0)
        print(f"[ rviz ] screenshot {png}: {stats}")
        self.assertTrue(stats, f"no 3D view (background {background}) in the screenshot {png}")
        self.assertGreaterEqual(stats["background"], MIN_BACKGROUND, f"3D view too small: {png}")
        self.assertLessEqual(stats["background"], MAX_BACKGROUND, f"empty scene: {png}")
        self.assertGreaterEqual(stats["green"], MIN_GREEN, f"no free-zone (green) markers: {png}")
        with Image.open(png) as image:
            self.assertEqual(image.size, SCREEN)
        return stats

    def test_rviz_shows_robot_and_zone_markers(self):
        helpers.wait_for_pipeline(STARTUP_TIMEOUT)
        out = helpers.artifact_dir("rviz")
        rest_png = os.path.join(out, "sca_rviz_rest.png")
        png = os.path.join(out, "sca_rviz.png")
        for p in (rest_png, png):
            if os.path.exists(p):
                os.remove(p)
        xvfb, display = helpers.start_xvfb(*SCREEN)
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1", QT_X11_NO_MITSHM="1")
        rviz = helpers.roslaunch_include("rviz", env=env, log=os.path.join(out, "rviz.log"))
        background = background_colour()
        try:
            # The robot at its rest posture, where it starts: the view of the shipped config is
            # the same in every run (after a case the robot may have walked and turned).
            stats = self.screenshot(rviz, display, background, rest_png,
                                    lambda s: complete(s, robot=True, warm=False))
            self.assertGreaterEqual(stats["robot"], MIN_ROBOT, f"no robot model: {rest_png}")
            # A hand inside the yellow zone: its markers.
            targets = helpers.Targets()
            case = rospy.get_param("~case", "fig5b_inside_yellow")
            if case == "hands_together":
                first, second = list(helpers.effector_frames())[:2]
                final = targets.go(first, targets.position(second), REACH_TOLERANCE, REACH_TIMEOUT, targets.WORLD)
            else:
                final = helpers.run_case(targets, case, REACH_TOLERANCE, REACH_TIMEOUT)
            print(f"[ rviz ] the hand moved to the {case} target: {final:.4f} m from it")
            stats = self.screenshot(rviz, display, background, png, lambda s: complete(s, robot=False, warm=True))
            self.assertGreaterEqual(stats["warm"], MIN_WARM, f"no warning/yellow zone or target markers: {png}")
        finally:
            rviz.stop()
            xvfb.stop()


if __name__ == "__main__":
    rospy.init_node("rviz_screenshot_test")
    rostest.rosrun(helpers.PKG, "rviz_screenshot", RvizScreenshotTest)
