#!/usr/bin/env python3
"""rostest of the interactive markers (target_markers, node of target_markers.test), with the
test node in rviz's place: it reads the server's markers and publishes InteractiveMarkerFeedback
on sca_target_markers/feedback as rviz does when a marker is dragged or its menu used.
Checks:
- the server offers a target per effector and the obstacle sphere interactive_sphere, of the
  default radius (~obstacle_radius) at the default ~obstacle_position in the root frame, with
  the menu entry "remove obstacle"; no obstacle set goes out before the sphere is dragged;
- dragging the sphere publishes on `obstacles` a set of that one SPHERE at the dragged position
  in the marker's frame; a burst of pose updates is thinned to the tool's rate, and letting go
  always publishes where it was let go; "remove obstacle" publishes the empty set;
- dragging a hand target publishes <effector>/target there;
- a bad ~obstacle_radius or ~obstacle_position stops the tool with an error naming it."""
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PointStamped, Pose
from self_collision_avoidance.msg import Obstacles
from shape_msgs.msg import SolidPrimitive
from visualization_msgs.msg import InteractiveMarkerFeedback, InteractiveMarkerInit

PKG = "self_collision_avoidance"
SERVER = "sca_target_markers"
SPHERE = "interactive_sphere"
DEFAULT_RADIUS = 0.08  # m, ~obstacle_radius
DEFAULT_POSITION = (0.40, 0.0, 0.95)  # m, ~obstacle_position
TIMEOUT = 30.0  # s
PUBLISH_PERIOD = 0.05  # s, the tool's pose updates at most every this while dragged
QUIET = 1.0  # s without a message: none is coming


class Recorder:
    """Every message of a topic, in order."""

    def __init__(self, name, kind):
        self.messages = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(name, kind, self.callback, queue_size=100)

    def callback(self, msg):
        with self.lock:
            self.messages.append(msg)

    def count(self):
        with self.lock:
            return len(self.messages)

    def wait_for(self, count, timeout=TIMEOUT):
        end = time.monotonic() + timeout
        while self.count() < count and time.monotonic() < end:
            time.sleep(0.01)
        with self.lock:
            return list(self.messages)


def feedback(marker, event, position=(0.0, 0.0, 0.0), frame="odom", menu_entry=0):
    msg = InteractiveMarkerFeedback()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    msg.client_id = "/target_markers_test"
    msg.marker_name = marker
    msg.event_type = event
    msg.menu_entry_id = menu_entry
    msg.pose = Pose()
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = position
    msg.pose.orientation.w = 1.0
    return msg


class TargetMarkersTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.obstacles = Recorder("obstacles", Obstacles)
        cls.targets = Recorder("left_arm/target", PointStamped)
        cls.feedback = rospy.Publisher(f"{SERVER}/feedback", InteractiveMarkerFeedback, queue_size=100)
        cls.init = rospy.wait_for_message(f"{SERVER}/update_full", InteractiveMarkerInit, timeout=TIMEOUT)
        end = time.monotonic() + TIMEOUT
        while cls.feedback.get_num_connections() == 0 and time.monotonic() < end:
            time.sleep(0.05)
        time.sleep(QUIET)  # the latched set, if the tool had published one at start

    def send(self, msg):
        self.feedback.publish(msg)

    def test_1_markers_offered_and_no_obstacle_before_a_drag(self):
        markers = {m.name: m for m in self.init.markers}
        self.assertIn("left_arm", markers)
        self.assertIn("right_arm", markers)
        self.assertIn(SPHERE, markers)
        sphere = markers[SPHERE]
        root = markers["left_arm"].header.frame_id
        self.assertEqual(sphere.header.frame_id, root)
        p = sphere.pose.position
        for value, expected in zip((p.x, p.y, p.z), DEFAULT_POSITION):
            self.assertAlmostEqual(value, expected, places=6)
        shapes = [m for c in sphere.controls for m in c.markers]
        self.assertEqual(len(shapes), 1)
        self.assertAlmostEqual(shapes[0].scale.x, 2 * DEFAULT_RADIUS, places=6)
        self.assertIn("remove obstacle", [e.title for e in sphere.menu_entries])
        self.assertEqual(self.obstacles.count(), 0, "an obstacle set went out before the sphere was dragged")

    def test_2_dragging_the_sphere_publishes_it_and_remove_clears(self):
        start = self.obstacles.count()
        self.send(feedback(SPHERE, InteractiveMarkerFeedback.POSE_UPDATE, (0.30, 0.10, 0.90)))
        messages = self.obstacles.wait_for(start + 1)
        self.assertGreater(len(messages), start, "no obstacle set after a pose update of the sphere")
        msg = messages[start]
        self.assertEqual(msg.header.frame_id, "odom")
        self.assertEqual(len(msg.obstacles), 1)
        o = msg.obstacles[0]
        self.assertEqual(o.id, SPHERE)
        self.assertEqual(o.shape.type, SolidPrimitive.SPHERE)
        self.assertEqual(len(o.shape.dimensions), 1)
        self.assertAlmostEqual(o.shape.dimensions[0], DEFAULT_RADIUS, places=9)
        self.assertAlmostEqual(o.pose.position.x, 0.30, places=9)
        self.assertAlmostEqual(o.pose.position.y, 0.10, places=9)
        self.assertAlmostEqual(o.pose.position.z, 0.90, places=9)
        self.assertAlmostEqual(o.pose.orientation.w, 1.0, places=9)

        # A drag: pose updates far faster than the tool's rate, then letting go.
        time.sleep(2 * PUBLISH_PERIOD)
        start = self.obstacles.count()
        updates = 20
        began = time.monotonic()
        for k in range(updates):
            self.send(feedback(SPHERE, InteractiveMarkerFeedback.POSE_UPDATE, (0.30, 0.10 - 0.01 * k, 0.90)))
            time.sleep(0.002)
        self.send(feedback(SPHERE, InteractiveMarkerFeedback.MOUSE_UP, (0.35, -0.15, 0.95)))
        elapsed = time.monotonic() - began
        time.sleep(QUIET)
        messages = self.obstacles.wait_for(start + 1)[start:]
        self.assertGreaterEqual(len(messages), 2, "neither the drag nor the release published")
        self.assertLessEqual(len(messages), 2 + int(elapsed / PUBLISH_PERIOD), "the drag was not thinned")
        last = messages[-1].obstacles[0].pose.position
        self.assertAlmostEqual(last.x, 0.35, places=9)
        self.assertAlmostEqual(last.y, -0.15, places=9)
        self.assertAlmostEqual(last.z, 0.95, places=9)

        sphere = next(m for m in self.init.markers if m.name == SPHERE)
        remove = next(e.id for e in sphere.menu_entries if e.title == "remove obstacle")
        start = self.obstacles.count()
        self.send(feedback(SPHERE, InteractiveMarkerFeedback.MENU_SELECT, (0.35, -0.15, 0.95), menu_entry=remove))
        messages = self.obstacles.wait_for(start + 1)
        self.assertGreater(len(messages), start, "no set after 'remove obstacle'")
        self.assertEqual(messages[start].obstacles, [])
        self.assertEqual(messages[start].header.frame_id, "odom", "the empty set needs a frame too")

    def test_3_dragging_a_hand_target_publishes_it(self):
        start = self.targets.count()
        self.send(feedback("left_arm", InteractiveMarkerFeedback.MOUSE_UP, (0.25, 0.20, 0.80)))
        messages = self.targets.wait_for(start + 1)
        self.assertGreater(len(messages), start)
        p = messages[start].point
        self.assertAlmostEqual(p.x, 0.25, places=9)
        self.assertAlmostEqual(p.y, 0.20, places=9)
        self.assertAlmostEqual(p.z, 0.80, places=9)

    def test_4_bad_parameters_are_named(self):
        cases = (("obstacle_radius", "-0.1"), ("obstacle_radius", "nan"), ("obstacle_position", "[0.4, 0]"),
                 ("obstacle", "maybe"))
        for k, (name, value) in enumerate(cases):
            # A node name of its own each: the private parameters of a run stay on the server.
            p = subprocess.run(["rosrun", PKG, "target_markers", f"__name:=target_markers_bad_{k}",
                                "_marker_scale:=0.06", f"_{name}:={value}"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
            self.assertEqual(p.returncode, 1, f"{name}={value}: {p.stdout}")
            self.assertIn(f"'~{name}'", p.stdout, f"{name}={value}")


if __name__ == "__main__":
    rospy.init_node("target_markers_test")
    rostest.rosrun(PKG, "target_markers_test", TargetMarkersTest)
