#!/usr/bin/env python3
"""rostest of bad start-up configurations (docs/robustness.md), node of bad_config.test.

For each bad configuration (parameters in a namespace of their own) every nodelet of the
pipeline is loaded into the running manager through its load_nodelet service, as `nodelet load`
does. Each load must fail, the manager must not list the nodelet afterwards (no half-started
pipeline), and the nodelet must have said why, in one FATAL message naming the parameter.
"""
import copy
import os
import sys
import time
import unittest

import rospy
import rostest
import yaml
from nodelet.srv import NodeletList, NodeletLoad
from rosgraph_msgs.msg import Log

PKG = "self_collision_avoidance"
SOURCE = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
MANAGER = "/sca_manager"
NODELETS = ["SelfDistanceNodelet", "CollisionAvoidanceNodelet", "MotionControlNodelet", "KinematicSimNodelet"]


def read(path):
    with open(os.path.join(SOURCE, path)) as f:
        return f.read()


def load_yaml(path):
    return yaml.safe_load(read(path))


class BadConfigTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.log = []
        rospy.Subscriber("/rosout", Log, lambda m: cls.log.append(m), queue_size=1000)
        rospy.wait_for_service(MANAGER + "/load_nodelet", timeout=60.0)
        cls.load = rospy.ServiceProxy(MANAGER + "/load_nodelet", NodeletLoad)
        cls.list = rospy.ServiceProxy(MANAGER + "/list", NodeletList)
        cls.humanoid_urdf = read("urdf/humanoid.urdf")
        cls.humanoid_yaml = load_yaml("config/humanoid.yaml")

    def refused_everywhere(self, case, urdf, config, expected):
        """Sets the parameters under /<case>, loads every nodelet there; each must refuse."""
        ns = "/" + case
        if urdf is not None:
            rospy.set_param(ns + "/robot_description", urdf)
        if config is not None:
            rospy.set_param(ns + "/sca_config", config)
        for nodelet in NODELETS:
            name = ns + "/" + nodelet
            started = time.time()
            try:
                # onInit's exception reaches the service call (roscpp answers with an error), or
                # the loader catches it and answers success=false: either way refused.
                loaded = self.load(name=name, type=PKG + "/" + nodelet, remap_source_args=[], remap_target_args=[],
                                   my_argv=[], bond_id="").success
            except rospy.ServiceException:
                loaded = False
            self.assertFalse(loaded, f"{case}: {nodelet} started with a bad configuration")
            self.assertNotIn(name, self.list().nodelets, f"{case}: {nodelet} half-started (still listed)")
            # One FATAL message from the nodelet naming the problem (rosout may lag a little).
            deadline = time.time() + 5.0
            found = []
            while time.time() < deadline and not found:
                found = [m for m in self.log if m.level == Log.FATAL and m.header.stamp.to_sec() >= started - 1.0
                         and nodelet in m.msg and expected in m.msg]
                time.sleep(0.05)
            self.assertTrue(found, f"{case}: no FATAL message from {nodelet} containing '{expected}'")
            self.assertEqual(len(found), 1, f"{case}: more than one message: {[m.msg for m in found]}")
        self.assertEqual([n for n in self.list().nodelets if n.startswith(ns + "/")], [])

    def test_broken_yaml_not_a_map(self):
        # What a robot YAML that did not parse into a map leaves on the parameter server.
        self.refused_everywhere("not_a_map", self.humanoid_urdf, "zones: [0.1, 0.05", "must be a map")

    def test_broken_yaml_wrong_structure(self):
        config = copy.deepcopy(self.humanoid_yaml)
        config["segments"] = 5
        self.refused_everywhere("wrong_structure", self.humanoid_urdf, config, "segments: must be a list")

    def test_capsule_model_of_another_urdf(self):
        self.refused_everywhere("other_urdf", self.humanoid_urdf, load_yaml("config/biped7.yaml"), "unknown link")

    def test_missing_robot_description(self):
        self.refused_everywhere("no_urdf", None, self.humanoid_yaml, "robot_description' (the URDF) is not set")

    def test_meshes_only_urdf_without_capsule_model(self):
        config = copy.deepcopy(load_yaml("config/biped7.yaml"))
        del config["segments"]
        self.refused_everywhere("meshes_only", read("urdf/biped7.urdf"), config, "no capsule model")

    def test_zones_out_of_order(self):
        config = copy.deepcopy(self.humanoid_yaml)
        config["zones"] = {"warning": 0.05, "yellow": 0.1, "red": 0.003}
        self.refused_everywhere("zones_out_of_order", self.humanoid_urdf, config, "need 0 < red < yellow <= warning")

    def test_bad_input_checks(self):
        config = copy.deepcopy(self.humanoid_yaml)
        config["input_checks"]["max_target_distance"] = -1.0
        self.refused_everywhere("bad_input_checks", self.humanoid_urdf, config, "input_checks.max_target_distance")

    def test_cycle_thread_not_a_bool(self):
        for nodelet in NODELETS:
            rospy.set_param("/bad_cycle_thread/%s/cycle_thread" % nodelet, "yes")
        self.refused_everywhere("bad_cycle_thread", self.humanoid_urdf, self.humanoid_yaml, "cycle_thread")


if __name__ == "__main__":
    rospy.init_node("bad_config_test")
    rostest.rosrun(PKG, "bad_config", BadConfigTest, sys.argv)
