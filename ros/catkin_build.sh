#!/usr/bin/env bash
# The two ROS packages built the catkin way (docs/ros.md, "In a catkin
# workspace"): omniwbc installed into a scratch prefix, a workspace whose src/
# links ros/omniwbc_msgs, ros/spencer_tracking_msgs and ros/omniwbc_ros, catkin_make against the prefix;
# then the messages import in Python and the nodes exist and link.
set -euo pipefail
build_dir=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/ws/src"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log" 2>&1 || { cat "$work/install.log"; exit 1; }
ln -s "$here/omniwbc_msgs" "$here/spencer_tracking_msgs" "$here/omniwbc_ros" "$work/ws/src/"
export PATH=/usr/bin:$PATH  # Debian's python3 for catkin and the generators
(cd "$work/ws" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=OFF > "$work/catkin.log" 2>&1) || { tail -50 "$work/catkin.log"; exit 1; }
set +u
source "$work/ws/devel/setup.bash"
set -u
for node in omniwbc_controller omniwbc_sim omniwbc_safety; do
  bin="$work/ws/devel/lib/omniwbc_ros/$node"
  [ -x "$bin" ] || { echo "catkin_build: $node was not built"; exit 1; }
  ldd "$bin" | grep -q "not found" && { echo "catkin_build: $node does not link"; ldd "$bin"; exit 1; }
done
/usr/bin/python3 -c "from omniwbc_msgs.msg import ControllerState, SafetyState, TrajectoryGoal; from spencer_tracking_msgs.msg import TrackedPersons; from omniwbc_ros.cfg import ImpedanceConfig; print('catkin_build: messages and the reconfigure description import')"
rm -rf "$work"
echo "catkin_build: omniwbc_msgs, spencer_tracking_msgs and omniwbc_ros built in a catkin workspace"
