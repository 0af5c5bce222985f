#!/usr/bin/env python3
"""rostest of faults at run time (docs/robustness.md), node of faults.test.

The pipeline runs as launch/bringup.launch starts it (one manager, the simulator in it; bond:=false
so that a nodelet unloaded through the manager does not end the launch). While an arm moves to a
target, the test unloads a nodelet through the manager's unload_nodelet service and loads it
again through load_nodelet (same name and type; its parameters stay on the parameter server):

  a. motion_control: the simulator holds (joint states stop changing, command timeout); after the
     reload the first joint_command starts from the measured state it was computed from (no
     jump), every joint-state step stays within the velocity limits, the arm reaches the target.
  b. self_distance: the motion control holds (no avoidance output: the guard is stale) and its
     diagnostics say ERROR naming the guard; after the reload it moves again and reaches.
  c. an emergency stop latched, then collision_avoidance unloaded and reloaded: emergency_stop is
     true again after the restart (re-latched from ~latched_stop), the motion control keeps
     holding, until reset_emergency_stop releases it; then the arm reaches a target again.

With ~scenario:=manager (faults_manager.test: the simulator standalone, in a process of its
own; the test starts the manager itself and loads the pipeline into it through load_nodelet):

  d. the manager process killed (SIGKILL) mid-motion: the simulator holds; a new manager with the
     pipeline loaded again: the first command starts from the measured state, no joint-state
     step beyond the velocity limits, the arm reaches the target.

Only generous "within N s" waits; no timing assertions.
"""
import math
import os
import signal
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from self_collision_avoidance.msg import AvoidanceState
from self_collision_avoidance.srv import ResetEmergencyStop
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Empty

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_test_helpers as helpers  # noqa: E402

REACH_TOLERANCE = 0.01  # m
REACH_TIMEOUT = 30.0  # s
WAIT = 10.0  # s, generous bound of every "within" below
STILL = 1e-9  # rad or m: a joint-state step no larger than this is "not moving"
STILL_TIME = 0.5  # s of joint states without motion that count as "holding"
MOVED = 0.03  # m the wrist must have moved before a fault is injected ("mid-motion")
FAR = 0.1  # m the wrist must still be from its target when the fault is injected
# Frame `feet`: in front of and above the shoulder-side wrist's rest position (0.21, 0.243, 0.689),
# about 0.26 m from it, outside the yellow zone all the way (reached in about 1.5 s).
LEFT_TARGET = [0.35, 0.30, 0.90]
INSIDE_LEFT_THIGH = [0.0, 0.10, 0.55]  # feet frame; the avoidance off, the hand goes straight in
RATE_SLACK = 1e-6  # relative slack on velocity limit * dt (floating point of the stamps)


def velocity_limits(urdf):
    """{joint: velocity limit} of the movable joints of the URDF text."""
    limits = {}
    for joint in helpers.movable_joints(urdf):
        limit = joint.find("limit")
        if limit is not None:
            limits[joint.get("name")] = float(limit.get("velocity"))
    return limits


class Recorder:
    """joint_states, joint_command, emergency_stop and /diagnostics of the motion control."""

    def __init__(self):
        self.lock = threading.Lock()
        self.states = []  # (stamp s, arrival monotonic s, {name: position})
        self.commands = []  # (stamp s, arrival monotonic s, {name: position})
        self.stops = []  # (arrival monotonic s, bool)
        self.diagnostics = []  # (arrival monotonic s, DiagnosticStatus of the motion control)
        rospy.Subscriber("joint_states", JointState, self._state, queue_size=2000, tcp_nodelay=True)
        rospy.Subscriber("joint_command", JointState, self._command, queue_size=2000, tcp_nodelay=True)
        rospy.Subscriber("emergency_stop", Bool, self._stop, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._diagnostics, queue_size=100)

    def _state(self, msg):
        with self.lock:
            self.states.append((msg.header.stamp.to_sec(), time.monotonic(), dict(zip(msg.name, msg.position))))
            del self.states[:-20000]

    def _command(self, msg):
        with self.lock:
            self.commands.append((msg.header.stamp.to_sec(), time.monotonic(), dict(zip(msg.name, msg.position))))
            del self.commands[:-20000]

    def _stop(self, msg):
        with self.lock:
            self.stops.append((time.monotonic(), msg.data))

    def _diagnostics(self, msg):
        with self.lock:
            for s in msg.status:
                if "motion control" in s.name:
                    self.diagnostics.append((time.monotonic(), s))

    def states_since(self, t):
        with self.lock:
            return [s for s in self.states if s[1] >= t]

    def commands_since(self, t):
        with self.lock:
            return [c for c in self.commands if c[1] >= t]

    def stops_since(self, t):
        with self.lock:
            return [s for s in self.stops if s[0] >= t]

    def diagnostics_since(self, t):
        with self.lock:
            return [d for d in self.diagnostics if d[0] >= t]


def largest_step(a, b):
    return max(abs(b[n] - a[n]) for n in a if n in b)


class FaultsBase(unittest.TestCase):
    @classmethod
    def setup_common(cls):
        cls.rec = Recorder()
        cls.targets = helpers.Targets()
        cls.limits = velocity_limits(rospy.get_param("/robot_description"))
        cls.command_timeout = rospy.get_param(helpers.CONFIG + "/simulation/command_timeout")
        cls.guard_timeout = rospy.get_param(helpers.CONFIG + "/motion_control/guard_timeout")
        cls.control_period = 1.0 / rospy.get_param(helpers.CONFIG + "/motion_control/control_rate")
        # A command starts at most command_lead velocity steps ahead of its joint state
        # (include/self_collision_avoidance/motion_control.h, step 1), then moves one.
        cls.command_steps = 1.0 + rospy.get_param(helpers.CONFIG + "/motion_control/command_lead")
        cls.left = LEFT_TARGET
        cls.right = [LEFT_TARGET[0], -LEFT_TARGET[1], LEFT_TARGET[2]]  # its mirror image
        cls.clear_pubs = {e: rospy.Publisher(f"{e}/clear_target", Empty, queue_size=1, latch=True)
                          for e in ("left_arm", "right_arm")}

    @classmethod
    def connect_manager(cls):
        cls.nodelets = helpers.NodeletManager()

    def load_nodelet(self, name):
        self.nodelets.load(name)

    # --- helpers -----------------------------------------------------------------------------
    def restart(self, name, action):
        """Unloads /name from the manager, runs action(), loads it again (same name and type)."""
        self.nodelets.unload(name)
        action()
        loaded = time.monotonic()
        self.load_nodelet(name)
        return loaded

    def start_motion(self, effector, target):
        """Publishes the target and returns once the wrist has moved MOVED towards it."""
        start = self.targets.distance(effector, target)
        self.assertLess(start, math.inf, f"no tf of the {effector} wrist")
        self.assertGreater(start, MOVED + FAR, f"{effector} already near the target")
        self.targets.publish(effector, target)
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and self.targets.distance(effector, target) > start - MOVED:
            time.sleep(0.005)
        d = self.targets.distance(effector, target)
        self.assertLessEqual(d, start - MOVED, f"{effector} did not start moving to {target}")
        self.assertGreater(d, FAR, f"{effector} too near {target} at the fault")

    def assert_held_short(self, effector, target, what):
        """Holding mid-motion: the wrist stopped short of its target (it did not go on)."""
        d = self.targets.distance(effector, target)
        self.assertGreater(d, 3 * REACH_TOLERANCE, f"{what}: {effector} went on to {target} ({d} m)")

    def wait_still(self, since, what):
        """Waits (within WAIT s) until STILL_TIME s of joint states after `since` without motion;
        returns the monotonic time the stillness began."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            states = self.rec.states_since(since)
            for i in range(1, len(states)):
                if largest_step(states[i - 1][2], states[i][2]) > STILL:
                    continue
                quiet = [s for s in states[i:] if s[1] <= states[i][1] + STILL_TIME + 1.0]
                moving = any(largest_step(quiet[k - 1][2], quiet[k][2]) > STILL for k in range(1, len(quiet)))
                if not moving and quiet[-1][1] - states[i][1] >= STILL_TIME:
                    return states[i][1]
            time.sleep(0.1)
        self.fail(f"{what}: the joint states did not stop changing within {WAIT} s")

    def assert_still(self, since, duration, what):
        """The joint states after `since` do not change for `duration` s."""
        time.sleep(duration)
        states = self.rec.states_since(since)
        self.assertGreater(len(states), 10, f"{what}: no joint states")
        step = max(largest_step(states[i - 1][2], states[i][2]) for i in range(1, len(states)))
        self.assertLessEqual(step, STILL, f"{what}: the joints moved ({step} per joint state)")

    def assert_moves(self, since, what):
        """Within WAIT s after `since` the joint states change."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            states = self.rec.states_since(since)
            if any(largest_step(states[i - 1][2], states[i][2]) > STILL for i in range(1, len(states))):
                return
            time.sleep(0.1)
        self.fail(f"{what}: the joints did not move within {WAIT} s")

    def assert_steps_within_limits(self, since, what):
        """Every consecutive joint-state step after `since` within velocity limit * dt."""
        states = self.rec.states_since(since)
        self.assertGreater(len(states), 10, f"{what}: no joint states")
        for (t0, _, a), (t1, _, b) in zip(states, states[1:]):
            dt = t1 - t0
            self.assertGreater(dt, 0.0, f"{what}: joint-state stamps not increasing")
            for name, limit in self.limits.items():
                if name in a and name in b:
                    self.assertLessEqual(abs(b[name] - a[name]), limit * dt * (1 + RATE_SLACK) + STILL,
                                         f"{what}: {name} jumped {b[name] - a[name]} in {dt} s")

    def reach(self, effector, target, what):
        d = self.targets.go(effector, target, REACH_TOLERANCE, REACH_TIMEOUT)
        self.assertLessEqual(d, REACH_TOLERANCE, f"{what}: {effector} ended {d} m from {target}")

    def wait_diagnostics(self, since, level, words, what):
        deadline = time.monotonic() + WAIT
        seen = []
        while time.monotonic() < deadline:
            seen = self.rec.diagnostics_since(since)
            for _, s in seen:
                if s.level == level and all(w in s.message for w in words):
                    return s
            time.sleep(0.1)
        self.fail(f"{what}: no motion control diagnostics at level {level} with {words} within {WAIT} s; "
                  f"seen: {[(s.level, s.message) for _, s in seen[-5:]]}")

    def assert_first_command_from_measured(self, loaded, since):
        """The first command after `loaded` starts from the measured state it was computed from
        (its stamp): within 1 + command_lead control periods at the velocity limits of it (a fresh
        controller's very first step: one; the first one recorded may be a later one)."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and not self.rec.commands_since(loaded):
            time.sleep(0.05)
        commands = self.rec.commands_since(loaded)
        self.assertTrue(commands, "no joint_command after the reload")
        stamp, _, first = commands[0]
        # The joint state and the command reach this node over two connections from two
        # processes (the simulator, the manager): the command can arrive before the state it was
        # computed from. Wait for the states to catch up with the command's stamp.
        while time.monotonic() < deadline and not [s for s in self.rec.states_since(since) if s[0] >= stamp - 1e-6]:
            time.sleep(0.05)
        states = self.rec.states_since(since)
        measured = [s for s in states if abs(s[0] - stamp) < 1e-6]
        before = [s[0] for s in states if s[0] < stamp]
        after = [s[0] for s in states if s[0] > stamp]
        self.assertTrue(measured, f"no joint state stamped {stamp} (the first command's) among the {len(states)} "
                        f"recorded; nearest {stamp - before[-1] if before else None} s before, "
                        f"{after[0] - stamp if after else None} s after")
        rest = rospy.get_param(helpers.CONFIG + "/rest_posture", {})
        moved_from_rest = max([abs(measured[0][2][n] - v) for n, v in rest.items() if n in measured[0][2]] + [0.0])
        for name, limit in self.limits.items():
            if name in first and name in measured[0][2]:
                self.assertLessEqual(abs(first[name] - measured[0][2][name]),
                                     limit * self.command_steps * self.control_period * (1 + RATE_SLACK) + STILL,
                                     f"first command after the reload jumps in {name}")
        rospy.loginfo("faults: first command after the reload within its lead of the measured state "
                      "(the arm was up to %.3f rad from the rest posture)", moved_from_rest)


class NodeletFaultsTest(FaultsBase):
    """a-c: nodelets unloaded and loaded again in the running bringup (faults.test)."""

    @classmethod
    def setUpClass(cls):
        cls.setup_common()
        helpers.wait_for_pipeline(60.0)
        cls.connect_manager()

    # --- a. the motion control restarted ------------------------------------------------------
    def test_a_motion_control_restart(self):
        self.start_motion("left_arm", self.left)
        unloaded = [0.0]

        def while_unloaded():
            unloaded[0] = time.monotonic()
            # The simulator holds on its command timeout: the joints stop within it (+ margin).
            still = self.wait_still(unloaded[0], "motion_control unloaded")
            self.assertLess(still - unloaded[0], self.command_timeout + WAIT)
            self.assert_still(still, 1.0, "motion_control unloaded")
            self.assert_held_short("left_arm", self.left, "motion_control unloaded")
            self.assertEqual(self.rec.commands_since(still + 0.2), [], "joint_command without a motion control")

        loaded = self.restart("motion_control", while_unloaded)
        self.assert_first_command_from_measured(loaded, unloaded[0])
        self.reach("left_arm", self.left, "after the motion_control restart")
        self.assert_steps_within_limits(unloaded[0], "motion_control restart")

    # --- b. the guard (self distance) restarted -----------------------------------------------
    def test_b_guard_restart(self):
        self.start_motion("right_arm", self.right)
        unloaded = [0.0]

        def while_unloaded():
            unloaded[0] = time.monotonic()
            still = self.wait_still(unloaded[0], "self_distance unloaded")
            self.assertLess(still - unloaded[0], self.guard_timeout + WAIT)
            self.assert_still(still, 1.0, "self_distance unloaded")
            self.assert_held_short("right_arm", self.right, "self_distance unloaded")
            status = self.wait_diagnostics(unloaded[0], DiagnosticStatus.ERROR, ["guard"], "self_distance unloaded")
            rospy.loginfo("faults b: motion control diagnostics: %s", status.message)

        loaded = self.restart("self_distance", while_unloaded)
        self.assert_moves(loaded, "self_distance reloaded")
        self.wait_diagnostics(loaded, DiagnosticStatus.OK, [], "self_distance reloaded")
        self.reach("right_arm", self.right, "after the self_distance restart")
        self.assert_steps_within_limits(unloaded[0], "self_distance restart")

    # --- c. a latched emergency stop survives the restart of the avoidance --------------------
    def test_c_latched_stop_survives_restart(self):
        # Mid-motion the stop latches at a real red-zone entry: the avoidance is switched off
        # through dynamic_reconfigure (the stop stays in force) and the left hand is sent into
        # the left thigh.
        client = dynamic_reconfigure.client.Client("/collision_avoidance", timeout=WAIT)
        client.update_configuration({"enabled": False})
        triggered = time.monotonic()
        self.targets.publish("left_arm", INSIDE_LEFT_THIGH)
        deadline = time.monotonic() + 3 * WAIT
        while time.monotonic() < deadline and not any(s for _, s in self.rec.stops_since(triggered)):
            time.sleep(0.05)
        self.assertTrue(any(s for _, s in self.rec.stops_since(triggered)), "the emergency stop did not latch")
        client.update_configuration({"enabled": True})
        client.close()
        still = self.wait_still(triggered, "emergency stop")
        self.wait_diagnostics(still, DiagnosticStatus.WARN, ["emergency stop"], "emergency stop")
        self.assertTrue(rospy.has_param("/collision_avoidance/latched_stop"), "the stop was not recorded")

        loaded = self.restart("collision_avoidance", lambda: self.assert_still(still, 1.0, "avoidance unloaded"))
        # Re-latched: the new instance says true (latched topic), never false, and the motion
        # control keeps holding.
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and not self.rec.stops_since(loaded):
            time.sleep(0.05)
        after = self.rec.stops_since(loaded)
        self.assertTrue(after, "no emergency_stop from the restarted avoidance")
        self.assert_still(loaded, 2.0, "after the avoidance restart (stop latched)")
        after = self.rec.stops_since(loaded)
        self.assertTrue(all(s for _, s in after), f"the restarted avoidance released the stop: {after}")
        state = rospy.wait_for_message("avoidance_state", AvoidanceState, timeout=WAIT)
        self.assertTrue(state.emergency_stop)
        self.assertIn("restart", state.reason)

        reset = rospy.ServiceProxy("reset_emergency_stop", ResetEmergencyStop)
        rospy.wait_for_service("reset_emergency_stop", timeout=WAIT)
        released = time.monotonic()
        # Still inside the red zone: a plain reset is refused, a forced one enters the recovery
        # (the virtual force alone pushes the hand out, then the targets count again).
        response = reset(force=False, reason="faults test")
        self.assertFalse(response.success, response.message)
        self.clear_pubs["left_arm"].publish(Empty())
        response = reset(force=True, reason="faults test")
        self.assertTrue(response.success, response.message)
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and not any(not s for _, s in self.rec.stops_since(released)):
            time.sleep(0.05)
        self.assertTrue(any(not s for _, s in self.rec.stops_since(released)), "emergency_stop not released")
        self.assertFalse(rospy.has_param("/collision_avoidance/latched_stop"), "the reset stop is still recorded")
        self.assert_moves(released, "after the reset")  # back to the joint center
        self.reach("left_arm", self.left, "after the reset")
        self.assert_steps_within_limits(triggered, "avoidance restart")


class ManagerFaultTest(FaultsBase):
    """d: the manager process killed and started again (faults_manager.test)."""

    @classmethod
    def setUpClass(cls):
        cls.setup_common()
        cls.manager = None

    @classmethod
    def tearDownClass(cls):
        if cls.manager is not None:
            cls.manager.stop()

    def start_manager(self):
        """A nodelet manager process (as launch/include/manager.launch), the pipeline loaded into it."""
        log = os.path.join(helpers.artifact_dir("faults_manager"), f"manager_{time.monotonic():.0f}.log")
        type(self).manager = helpers.Process(
            ["rosrun", "nodelet", "nodelet", "manager", "__name:=" + helpers.MANAGER[1:]], log=log)
        self.connect_manager()
        for name in helpers.PIPELINE:
            self.load_nodelet(name)

    def test_d_manager_killed(self):
        self.start_manager()
        helpers.wait_for_pipeline(60.0)
        self.reach("right_arm", self.right, "before the fault")
        self.start_motion("left_arm", self.left)
        killed = time.monotonic()
        os.killpg(self.manager.proc.pid, signal.SIGKILL)
        self.manager.proc.wait()
        still = self.wait_still(killed, "manager killed")
        self.assert_still(still, 1.0, "manager killed")
        self.assert_held_short("left_arm", self.left, "manager killed")
        self.assertEqual(self.rec.commands_since(still + 0.2), [], "joint_command without a manager")
        started = time.monotonic()
        self.start_manager()
        self.assert_first_command_from_measured(started, killed)
        self.reach("left_arm", self.left, "after the manager restart")
        self.assert_steps_within_limits(killed, "manager restart")


if __name__ == "__main__":
    rospy.init_node("faults_test")
    scenario = rospy.get_param("~scenario", "nodelets")
    rostest.rosrun(helpers.PKG, "faults_" + scenario,
                   ManagerFaultTest if scenario == "manager" else NodeletFaultsTest)
