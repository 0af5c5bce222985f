# Sourced by the scripts: the ROS environment of a build. Debian 12 ships ROS 1 under /usr; a
# pyenv python3 earlier on PATH lacks the ROS python modules, so /usr/bin goes first.
export PATH=/usr/bin:$PATH
SCA_REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SCA_BUILD_DIR=${SCA_BUILD_DIR:-$SCA_REPO/build}
SCA_WS=$SCA_BUILD_DIR/.ws  # hidden: see scripts/build
export ROS_HOME=${ROS_HOME:-$SCA_BUILD_DIR/ros_home}
sca_source_devel() {
  # catkin's setup.bash reads unset variables
  set +u
  # shellcheck disable=SC1091
  source "$SCA_WS/devel/setup.bash"
  set -u
}
