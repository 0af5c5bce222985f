"""Shared by the python integration tests (rviz_screenshot.py, plot_bag_test.py, faults.py,
lockstep.py): the nodelet manager's services, the running pipeline seen from a test node, the
paper's cases of config/demo_cases.yaml as targets, helper processes (roslaunch of an include,
Xvfb) and the folder of the test artefacts."""
import os
import signal
import subprocess
import time
import xml.etree.ElementTree as ElementTree

import rospkg
import rospy
import tf2_ros
import yaml
from geometry_msgs.msg import PointStamped
from nodelet.srv import NodeletList, NodeletLoad, NodeletUnload
from self_collision_avoidance.msg import AvoidanceState

PKG = "self_collision_avoidance"
CONFIG = "/sca_config"  # the robot YAML on the parameter server (launch/include/robot.launch)
MANAGER = "/sca_manager"  # launch/include/manager.launch
# The nodelets by the names bringup.launch gives them; the pipeline is the first three.
NODELET_TYPES = {
    "self_distance": "SelfDistanceNodelet",
    "collision_avoidance": "CollisionAvoidanceNodelet",
    "motion_control": "MotionControlNodelet",
    "kinematic_sim": "KinematicSimNodelet",
}
PIPELINE = ("self_distance", "collision_avoidance", "motion_control")


def movable_joints(urdf):
    """The <joint> elements of the URDF text that are DOFs: revolute, prismatic or continuous,
    not mimic joints (as the core's KinematicModel counts them), in file order."""
    return [joint for joint in ElementTree.fromstring(urdf).iter("joint")
            if joint.get("type") in ("revolute", "prismatic", "continuous") and joint.find("mimic") is None]


def package_path(*parts):
    return os.path.join(rospkg.RosPack().get_path(PKG), *parts)


def artifact_dir(name):
    """ROS_HOME/test_artifacts/NAME (scripts/env.sh puts ROS_HOME in the build folder)."""
    path = os.path.join(rospkg.get_ros_home(), "test_artifacts", name)
    os.makedirs(path, exist_ok=True)
    return path


def wait_for_pipeline(timeout):
    """Blocks until the avoidance (the end of the pipeline) publishes; raises on timeout."""
    rospy.wait_for_message("avoidance_state", AvoidanceState, timeout=timeout)


def demo_case(name):
    """A case of config/demo_cases.yaml (effector, optional via point, target; frame `feet`)."""
    with open(package_path("config", "demo_cases.yaml")) as f:
        for case in yaml.safe_load(f)["cases"]:
            if case["name"] == name:
                return case
    raise KeyError(f"config/demo_cases.yaml has no case {name!r}")


def effector_frames():
    """{effector: tf frame} from the robot YAML's effectors."""
    return {e["name"]: e["frame"] for e in rospy.get_param(CONFIG + "/effectors")}


def zones():
    """(warning, yellow, red) in m from the robot YAML."""
    z = rospy.get_param(CONFIG + "/zones")
    return z["warning"], z["yellow"], z["red"]


class Targets:
    """Publishes effector targets (as `rostopic pub` or the interactive markers would) and
    watches the effectors through tf. A target given in the frame of the demo cases (the feet,
    which move when the robot walks) is fixed in the world frame once, when it is first sent, and
    sent and watched there."""

    FRAME = "feet"  # the frame of the demo cases
    WORLD = "odom"  # the robot's root frame: fixed while it walks
    REPUBLISH_PERIOD = 1.0  # s

    def __init__(self):
        self._pubs = {}
        self._frames = effector_frames()
        self._tf = tf2_ros.Buffer()
        self._listener = tf2_ros.TransformListener(self._tf)

    def _lookup(self, target_frame, source_frame, timeout=0.5):
        """The transform, or None while tf lacks it."""
        try:
            return self._tf.lookup_transform(target_frame, source_frame, rospy.Time(0), rospy.Duration(timeout))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None

    def to_world(self, point, timeout=10.0):
        """`point` (frame FRAME, as tf has it now) in the frame WORLD."""
        t = self._lookup(self.WORLD, self.FRAME, timeout)
        if t is None:
            raise AssertionError(f"no transform {self.FRAME} -> {self.WORLD} within {timeout} s")
        q, p = t.transform.rotation, t.transform.translation
        # Rotate by the unit quaternion q, then translate.
        x, y, z = point
        ix = q.w * x + q.y * z - q.z * y
        iy = q.w * y + q.z * x - q.x * z
        iz = q.w * z + q.x * y - q.y * x
        iw = -q.x * x - q.y * y - q.z * z
        return (ix * q.w + iw * -q.x + iy * -q.z - iz * -q.y + p.x,
                iy * q.w + iw * -q.y + iz * -q.x - ix * -q.z + p.y,
                iz * q.w + iw * -q.z + ix * -q.y - iy * -q.x + p.z)

    def publish(self, effector, point, frame=None):
        if effector not in self._pubs:
            self._pubs[effector] = rospy.Publisher(f"{effector}/target", PointStamped, queue_size=1, latch=True)
            time.sleep(0.5)  # let the subscribers connect
        msg = PointStamped()
        msg.header.frame_id = frame or self.FRAME
        msg.header.stamp = rospy.Time(0)  # the latest transform: the target is fixed on arrival
        msg.point.x, msg.point.y, msg.point.z = point
        self._pubs[effector].publish(msg)

    def distance(self, effector, point, frame=None):
        """The effector's distance to `point` (frame `frame`, default FRAME) in m; inf while tf
        lacks it."""
        t = self._lookup(frame or self.FRAME, self._frames[effector])
        if t is None:
            return float("inf")
        p = t.transform.translation
        return ((p.x - point[0]) ** 2 + (p.y - point[1]) ** 2 + (p.z - point[2]) ** 2) ** 0.5

    def position(self, effector, frame=None, timeout=10.0):
        """The effector's position in `frame` (default WORLD), as tf has it now."""
        t = self._lookup(frame or self.WORLD, self._frames[effector], timeout)
        if t is None:
            raise AssertionError(f"no transform {frame or self.WORLD} -> {self._frames[effector]} within {timeout} s")
        p = t.transform.translation
        return (p.x, p.y, p.z)

    def go(self, effector, point, tolerance, timeout, frame=None):
        """Publishes the target (frame FRAME, fixed in WORLD now; or `frame` WORLD itself) and
        waits until the effector is
        within `tolerance` (or `timeout` s passed); returns the last distance. The target is
        published again every REPUBLISH_PERIOD s, as an operator would: a target that arrives
        before the motion control's tf buffer has the frames is refused (untransformable) and not
        retried."""
        world = tuple(point) if frame == self.WORLD else self.to_world(point)
        self.publish(effector, world, self.WORLD)
        end = time.monotonic() + timeout
        next_publish = time.monotonic() + self.REPUBLISH_PERIOD
        d = self.distance(effector, world, self.WORLD)
        while d > tolerance and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.1)
            if time.monotonic() >= next_publish:
                self.publish(effector, world, self.WORLD)
                next_publish += self.REPUBLISH_PERIOD
            d = self.distance(effector, world, self.WORLD)
        return d


def run_case(targets, name, tolerance, timeout):
    """Drives a demo case: the via point (if any), then the target. Returns the final distance
    of the effector to the target (m)."""
    case = demo_case(name)
    if "via" in case:
        targets.go(case["effector"], case["via"], tolerance, timeout)
    return targets.go(case["effector"], case["target"], tolerance, timeout)


class NodeletManager:
    """A running nodelet manager's load_nodelet, unload_nodelet and list services (faults.py,
    lockstep.py). Each call raises AssertionError when the manager refuses it or its list
    disagrees afterwards."""

    def __init__(self, manager=MANAGER, timeout=60.0):
        rospy.wait_for_service(manager + "/load_nodelet", timeout=timeout)
        self._load = rospy.ServiceProxy(manager + "/load_nodelet", NodeletLoad)
        self._unload = rospy.ServiceProxy(manager + "/unload_nodelet", NodeletUnload)
        self._list = rospy.ServiceProxy(manager + "/list", NodeletList)

    def nodelets(self):
        return self._list().nodelets

    def load(self, name, remap=None):
        """Loads /name (a key of NODELET_TYPES), without a bond; its parameters are whatever the
        parameter server holds under /name. remap: {resolved topic: resolved topic}."""
        full = "/" + name
        remap = remap or {}
        if not self._load(name=full, type=PKG + "/" + NODELET_TYPES[name], remap_source_args=list(remap.keys()),
                          remap_target_args=list(remap.values()), my_argv=[], bond_id="").success:
            raise AssertionError(f"load_nodelet {full} refused")
        if full not in self.nodelets():
            raise AssertionError(f"load_nodelet {full}: not listed afterwards")

    def unload(self, name):
        full = "/" + name
        if full not in self.nodelets():
            raise AssertionError(f"unload_nodelet {full}: not loaded")
        if not self._unload(name=full).success:
            raise AssertionError(f"unload_nodelet {full} refused")
        if full in self.nodelets():
            raise AssertionError(f"unload_nodelet {full}: still listed afterwards")


class Process:
    """A helper process, stopped with SIGINT (then SIGKILL) like roslaunch stops its nodes."""

    def __init__(self, args, env=None, log=None):
        self.args = args
        self._log = open(log, "w") if log else subprocess.DEVNULL
        self.proc = subprocess.Popen(args, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def alive(self):
        return self.proc.poll() is None

    def stop(self, timeout=20.0):
        if self.alive():
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        if self._log is not subprocess.DEVNULL:
            self._log.close()
        return self.proc.returncode


def roslaunch_include(name, args=(), env=None, log=None):
    """roslaunch of launch/include/NAME.launch against the running master."""
    return Process(["roslaunch", package_path("launch", "include", name + ".launch"), *args], env=env, log=log)


def start_xvfb(width, height):
    """A virtual X display on a free number; returns (Process, ":N")."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", f"{width}x{height}x24",
                             "-nolisten", "tcp"], pass_fds=(write_fd,), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    if not number:
        raise RuntimeError("Xvfb did not start (is the package xvfb installed?)")
    p = Process.__new__(Process)
    p.args, p._log, p.proc = ["Xvfb"], subprocess.DEVNULL, proc
    return p, ":" + number
