#!/usr/bin/env python3
"""rostest of the lockstep protocol against a lost message (include/self_collision_avoidance/
lockstep.h), node of lockstep.test.

In lockstep the simulator waits for the joint_command of its current step; without it within
simulation.lockstep_grace it re-publishes /clock and that step's joint_states. The step
completes only if every stage answers the re-published joint state, whichever message was lost:
a stage that refused the repeated stamp (outside lockstep a repeated stamp is bad input) would
stop the simulation for good. The test plays the simulator and makes a stage miss the first
joint state of a step by loading it afterwards (load_nodelet):

  a. collision_avoidance loaded after the step's first joint state: self_distance computed
     that step with nobody listening; the re-published joint state must reach the avoidance and
     produce the step's joint_command.
  b. motion_control unloaded and loaded after the step's first joint state: the avoidance
     computed that step with no motion control; the re-published joint state must give the
     motion control the step's joint_center and task_intervals and so its joint_command.
  c. the real simulator (KinematicSimNodelet, lockstep) loaded while the motion control is
     unloaded: it must re-publish /clock and the joint states of its first step; once the motion
     control is loaded again, simulated time advances.
  d. a target that only the avoidance hears (its <effector>/target remapped): in lockstep the
     motion control takes the target of the step's task interval, so the arm moves. (The two
     nodelets' target listeners are separate threads; one that takes a target later than the
     other would leave the arm standing still while simulated time runs on.)

Only generous "within N s" waits on the wall clock; no timing assertions.
"""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
import xml.etree.ElementTree as ElementTree
from geometry_msgs.msg import PointStamped
from rosgraph_msgs.msg import Clock
from self_collision_avoidance.msg import SelfDistance, TaskIntervals
from sensor_msgs.msg import JointState

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_test_helpers as helpers  # noqa: E402

WAIT = 20.0  # s, wall clock: generous bound of every "within" below
REPUBLISH = 0.5  # s, wall clock: how often this node re-publishes a step (as lockstep_grace)
# Simulated times of the steps this node plays, before the real simulator's first step (one
# period after zero, 1 ms at the shipped rate): every stage refuses a stamp before its last one.
STEP_A = 0.0002  # s
STEP_B = 0.0004  # s


def dof_names_and_positions():
    """Every DOF of robot_description (moving, not mimic joints) at the rest posture of the
    robot YAML, else at 0 clamped into its limits."""
    rest = rospy.get_param(helpers.CONFIG + "/rest_posture", {})
    names, positions = [], []
    for joint in helpers.movable_joints(rospy.get_param("/robot_description")):
        name = joint.get("name")
        position = float(rest.get(name, 0.0))
        limit = joint.find("limit")
        if name not in rest and limit is not None and joint.get("type") != "continuous":
            position = min(max(position, float(limit.get("lower", 0.0))), float(limit.get("upper", 0.0)))
        names.append(name)
        positions.append(position)
    return names, positions


class Seen:
    """The stamps (s) seen on each topic, and the /clock times."""

    def __init__(self):
        self.lock = threading.Lock()
        self.stamps = {}
        self.subscribers = []
        for topic, kind in (("self_distance", SelfDistance), ("joint_center", JointState),
                            ("task_intervals", TaskIntervals), ("joint_command", JointState),
                            ("joint_states", JointState)):
            self.subscribers.append(rospy.Subscriber(topic, kind, self._stamp, callback_args=topic,
                                                     queue_size=1000, tcp_nodelay=True))
        self.subscribers.append(rospy.Subscriber("/clock", Clock, self._clock, queue_size=1000))

    def _stamp(self, msg, topic):
        with self.lock:
            self.stamps.setdefault(topic, []).append(msg.header.stamp.to_sec())

    def _clock(self, msg):
        with self.lock:
            self.stamps.setdefault("/clock", []).append(msg.clock.to_sec())

    def count(self, topic, stamp):
        with self.lock:
            return sum(1 for s in self.stamps.get(topic, []) if abs(s - stamp) < 1e-9)

    def latest(self, topic):
        with self.lock:
            values = self.stamps.get(topic, [])
            return max(values) if values else None


class LockstepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.nodelets = helpers.NodeletManager()
        cls.names, cls.positions = dof_names_and_positions()
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.state_pub = rospy.Publisher("joint_states", JointState, queue_size=10, tcp_nodelay=True)
        cls.seen = Seen()

    @staticmethod
    def wait_until(condition, what, timeout=WAIT):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return
            time.sleep(0.02)
        raise AssertionError(f"not within {timeout} s (wall clock): {what}")

    def load_nodelet(self, name, remap=None):
        self.nodelets.load(name, remap)

    def unload_nodelet(self, name):
        self.nodelets.unload(name)

    def publish_step(self, stamp):
        """What the simulator publishes for a step (and again on every re-publish)."""
        t = rospy.Time.from_sec(stamp)
        self.clock_pub.publish(Clock(clock=t))
        msg = JointState()
        msg.header.stamp = t
        msg.name = self.names
        msg.position = self.positions
        msg.velocity = [0.0] * len(self.names)
        self.state_pub.publish(msg)

    def republish_until(self, topics, stamp, what):
        """Re-publishes the step as the simulator does until a message stamped with it has
        arrived on each of `topics`. Every stage answers a repeated step with that step's
        outputs again, so each re-publish is another chance for this node's subscribers, which
        connect to a just loaded stage's publishers a while after the stage inside the manager
        does: one topic of the step can arrive here while another has not yet."""
        def missing():
            return [topic for topic in topics if self.seen.count(topic, stamp) == 0]

        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and missing():
            self.publish_step(stamp)
            time.sleep(REPUBLISH)
        self.assertEqual(missing(), [],
                         f"{what}: nothing stamped {stamp} on these after re-publishing its joint state for {WAIT} s")

    def test_a_avoidance_loaded_after_the_step(self):
        # Until the self distance (loaded by the launch) has computed the step.
        self.republish_until(["self_distance"], STEP_A, "the self distance alone")
        self.load_nodelet("collision_avoidance")
        self.load_nodelet("motion_control")
        self.republish_until(["task_intervals", "joint_center", "joint_command"], STEP_A,
                             "avoidance loaded after the step")

    def test_b_motion_control_loaded_after_the_step(self):
        self.unload_nodelet("motion_control")
        self.publish_step(STEP_B)
        self.wait_until(lambda: self.seen.count("task_intervals", STEP_B) > 0, f"task_intervals stamped {STEP_B}")
        self.wait_until(lambda: self.seen.count("joint_center", STEP_B) > 0, f"joint_center stamped {STEP_B}")
        self.load_nodelet("motion_control")
        self.republish_until(["joint_command"], STEP_B, "motion control loaded after the step")
        # The re-published step was answered with the same step's outputs, not computed anew
        # (computed anew, a repeated stamp is refused as bad input). Waited for: the repeat
        # travels on its own connection and may arrive after the joint_command it caused.
        self.wait_until(lambda: self.seen.count("task_intervals", STEP_B) > 1,
                        f"task_intervals stamped {STEP_B} sent again for the re-published step")

    def test_c_simulator_before_the_motion_control(self):
        self.unload_nodelet("motion_control")
        self.load_nodelet("kinematic_sim")
        # Its first step: /clock and joint_states again and again (the grace is 0.5 s).
        self.wait_until(lambda: self.seen.latest("/clock") is not None and self.seen.latest("/clock") > STEP_B,
                        "the simulator's /clock")
        first = self.seen.latest("/clock")
        self.wait_until(lambda: self.seen.count("/clock", first) >= 2 and self.seen.count("joint_states", first) >= 2,
                        f"the simulator re-publishing /clock and joint_states of its first step ({first} s)")
        self.assertEqual(self.seen.latest("/clock"), first, "simulated time advanced without a motion control")
        self.load_nodelet("motion_control")
        self.wait_until(lambda: self.seen.latest("/clock") > first + 0.1,
                        "simulated time advancing (0.1 s) once the motion control is loaded")

    def test_d_target_of_the_task_interval(self):
        # After c: the whole pipeline runs in lockstep. The avoidance again, its left_arm target
        # on a topic of its own.
        effector = sorted(helpers.effector_frames())[0]  # left_arm
        only_avoidance = "/avoidance_only/" + effector + "/target"
        self.unload_nodelet("collision_avoidance")
        self.load_nodelet("collision_avoidance", remap={"/" + effector + "/target": only_avoidance})
        urdf = ElementTree.fromstring(rospy.get_param("/robot_description"))
        children = {j.find("child").get("link") for j in urdf.iter("joint")}
        root = next(link.get("name") for link in urdf.iter("link") if link.get("name") not in children)
        arm = [j.get("name") for j in helpers.movable_joints(rospy.get_param("/robot_description"))
               if j.get("name").startswith(effector[0] + "_")]
        latest = {}
        lock = threading.Lock()

        def state(msg):
            with lock:
                latest.update(zip(msg.name, msg.position))

        sub = rospy.Subscriber("joint_states", JointState, state, queue_size=10)
        self.wait_until(lambda: all(name in latest for name in arm), f"joint_states with {arm}")
        with lock:
            before = {name: latest[name] for name in arm}
        target_pub = rospy.Publisher(only_avoidance, PointStamped, queue_size=1, latch=True)
        target = PointStamped()
        target.header.frame_id = root
        target.point.x, target.point.y, target.point.z = 0.3, 0.25, 1.0  # in front of the left shoulder
        target_pub.publish(target)

        def moved():
            with lock:
                return max(abs(latest[name] - before[name]) for name in arm) > 0.01

        self.wait_until(moved, f"an arm joint ({', '.join(arm)}) moving by 0.01 rad toward a target only the "
                               "avoidance heard")
        sub.unregister()


if __name__ == "__main__":
    rospy.init_node("lockstep_test")
    rostest.rosrun(helpers.PKG, "lockstep", LockstepTest)
