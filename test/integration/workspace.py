#!/usr/bin/env python3
"""rostest of the standard ROS workflow (workspace.test): the repository cloned into a user's
catkin workspace (here a temporary one, its src/ holding a link to the repository) after the
scripts have built in build/. rospack, catkin_pkg and roslaunch's resource search (roslib
find_resource, what `roslaunch PKG FILE` and `rosrun` use) must each find the package once, and
one of each launch file: nothing under build/ may be visible to them."""
import glob
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import catkin_pkg.packages
import rospkg
import rospy
import rostest

PKG = "self_collision_avoidance"


class WorkspaceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.repo = os.path.realpath(rospkg.RosPack().get_path(PKG))
        cls.ws = tempfile.mkdtemp(prefix="sca_user_ws_")
        os.makedirs(os.path.join(cls.ws, "src"))
        os.symlink(cls.repo, os.path.join(cls.ws, "src", PKG))
        cls.src = os.path.join(cls.ws, "src")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.ws)

    def test_the_scripts_have_built_in_build(self):
        # What the other checks are about: a private workspace of the scripts under build/.
        built = glob.glob(os.path.join(self.repo, "build", ".ws", "devel", "setup.bash")) + \
            glob.glob(os.path.join(self.repo, "build", "*", ".ws", "devel", "setup.bash"))
        self.assertTrue(built, f"no private workspace under {self.repo}/build (run scripts/build first)")

    def test_rospack_finds_one_package(self):
        rospack = rospkg.RosPack([self.src])
        self.assertEqual(rospack.list(), [PKG])
        self.assertEqual(os.path.realpath(rospack.get_path(PKG)), self.repo)

    def test_catkin_finds_one_package(self):
        found = catkin_pkg.packages.find_packages(self.src)
        self.assertEqual([p.name for p in found.values()], [PKG], sorted(found))

    def test_roslaunch_finds_one_of_each_launch_file(self):
        # As in a shell of the user's workspace: its src/ on ROS_PACKAGE_PATH, none of the
        # scripts' environment (catkin_find would add the private workspace's source space).
        env = {"PATH": "/usr/bin:/bin", "ROS_PACKAGE_PATH": self.src, "HOME": os.environ.get("HOME", "/tmp")}
        for name in ("bringup.launch", "experiment.launch", "bench.launch"):
            out = subprocess.run(
                ["/usr/bin/python3", "-c",
                 "import json, roslib.packages; print(json.dumps(roslib.packages.find_resource(%r, %r)))"
                 % (PKG, name)], env=env, capture_output=True, text=True, check=True)
            matches = json.loads(out.stdout)
            self.assertEqual(len(matches), 1, f"{name}: {matches}")
            self.assertEqual(os.path.realpath(matches[0]), os.path.join(self.repo, "launch", name))

if __name__ == "__main__":
    rospy.init_node("workspace_test")
    rostest.rosrun(PKG, "workspace", WorkspaceTest)
