#!/usr/bin/env python3
"""rostest of the install space (install_space.test): `make install` of the scripts' workspace
(what `catkin_make install` does), then, with only the install space sourced, `roslaunch
self_collision_avoidance bringup.launch` on a master of its own: the package resolves to the
install space, and the pipeline runs (joint_command and avoidance_state are published)."""
import os
import socket
import subprocess
import time
import unittest

import rospkg
import rospy
import rostest

PKG = "self_collision_avoidance"
UP_TIMEOUT = 60.0  # s for the pipeline to publish


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class InstallSpaceTest(unittest.TestCase):
    def test_bringup_from_the_install_space(self):
        # The package as the test runs it: <ws>/src/self_collision_avoidance (scripts/build).
        ws = os.path.dirname(os.path.dirname(rospkg.RosPack().get_path(PKG)))
        build = os.path.join(ws, "build")
        install = os.path.join(ws, "install")
        self.assertTrue(os.path.isfile(os.path.join(build, "Makefile")), f"no catkin build in {ws}")
        subprocess.run(["make", "-C", build, "install"], check=True, stdout=subprocess.DEVNULL)
        port = free_port()
        env = {k: v for k, v in os.environ.items()
               if not k.startswith("ROS_") and k not in ("CMAKE_PREFIX_PATH", "PYTHONPATH", "LD_LIBRARY_PATH",
                                                          "PKG_CONFIG_PATH")}
        env["PATH"] = "/usr/bin:/bin"
        env["ROS_HOME"] = os.environ.get("ROS_HOME", "/tmp")
        setup = os.path.join(install, "setup.bash")
        find = subprocess.run(["bash", "-c", f"source {setup} && rospack find {PKG}"], env=env,
                              capture_output=True, text=True, check=True)
        self.assertEqual(os.path.realpath(find.stdout.strip()), os.path.realpath(os.path.join(install, "share", PKG)))
        log = open(os.path.join(env["ROS_HOME"], "install_space_bringup.log"), "w")
        launch = subprocess.Popen(["bash", "-c", f"source {setup} && exec roslaunch --port {port} {PKG} bringup.launch"],
                                  env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            env["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
            for topic in ("/joint_command", "/avoidance_state"):
                deadline = time.monotonic() + UP_TIMEOUT
                got = False
                while time.monotonic() < deadline and not got:
                    r = subprocess.run(["bash", "-c", f"source {setup} && timeout 5 rostopic echo -n 1 {topic}"],
                                       env=env, capture_output=True, text=True)
                    got = r.returncode == 0 and "header" in r.stdout
                self.assertTrue(got, f"{topic} not published from the install space (log: {log.name})")
        finally:
            launch.send_signal(subprocess.signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                launch.kill()
            log.close()


if __name__ == "__main__":
    rospy.init_node("install_space_test")
    rostest.rosrun(PKG, "install_space", InstallSpaceTest)
