#!/usr/bin/env bash
# The rviz picture of docs/ros.md: `roslaunch omniwbc_ros sim.launch rviz:=true`
# on a virtual X display (Xvfb, Mesa's software OpenGL), a person 1.3 m from
# the tool (geometry_msgs/PoseArray on /omniwbc_safety/persons) and an
# equilibrium pose 0.3 m towards them so the base and the arm move; after the
# wait one frame of the screen is grabbed with ffmpeg's x11grab.
#   bash scripts/ros_screenshot.sh [BUILD_DIR [OUT.png [WAIT_S]]]
# Defaults: build, docs/images/ros_rviz.png, 8 s. Loopback only (ROS_HOSTNAME
# and the master on 127.0.0.1, on a free port; ROS_HOME in a temporary
# folder); every process it starts is stopped when it ends, on error too.
# ROS_SCREENSHOT_LOGS=DIR keeps the logs of roslaunch, the nodes and Xvfb there.
set -euo pipefail
set -m  # background jobs in their own process groups, SIGINT not ignored (roslaunch stops its nodes on it)
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=${2:-$src/docs/images/ros_rviz.png}
wait_s=${3:-8}
size=1280x800

tmp=$(mktemp -d)
pids=()
cleanup() {
  # Newest first: the publisher, roslaunch (SIGINT: it stops its nodes and
  # master), then Xvfb.
  for ((k = ${#pids[@]} - 1; k >= 0; k--)); do
    kill -INT "${pids[k]}" 2>/dev/null || true
    for _ in $(seq 200); do kill -0 "${pids[k]}" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "${pids[k]}" 2>/dev/null || true
    wait "${pids[k]}" 2>/dev/null || true
  done
  if [ -n "${ROS_SCREENSHOT_LOGS:-}" ]; then mkdir -p "$ROS_SCREENSHOT_LOGS" && cp -r "$tmp"/*.log "$tmp"/ros_home "$ROS_SCREENSHOT_LOGS"/ 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# A free X display, chosen by Xvfb itself.
Xvfb -displayfd 3 -screen 0 "${size}x24" -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
pids+=($!)
for _ in $(seq 50); do [ -s "$tmp/display" ] && break; sleep 0.1; done
[ -s "$tmp/display" ] || { cat "$tmp/xvfb.log" >&2; echo "ros_screenshot: Xvfb did not start" >&2; exit 1; }
export DISPLAY=":$(cat "$tmp/display")"
export LIBGL_ALWAYS_SOFTWARE=1

# ROS on loopback, as ros/run_rostest.sh runs the tests; the master on a free port.
source "$build/ros/setup.sh"
export PATH=/usr/bin:$PATH  # Debian's python3 for the ROS tools
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_HOSTNAME=127.0.0.1 ROS_IP=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:$port
export ROS_HOME=$tmp/ros_home
roslaunch -p "$port" omniwbc_ros sim.launch rviz:=true >"$tmp/roslaunch.log" 2>&1 &
pids+=($!)

# A person beyond the tool, off to one side (refreshed: the safety node forgets people
# after 1 s) and the equilibrium pose.
/usr/bin/python3 - "$wait_s" >"$tmp/publisher.log" 2>&1 <<'EOF' &
import copy, sys
import rospy
from geometry_msgs.msg import Pose, PoseArray, PoseStamped
rospy.init_node("ros_screenshot")
tool = rospy.wait_for_message("/omniwbc_sim/tool_pose", PoseStamped, timeout=120)
person = PoseArray()
person.header.frame_id = "odom"
p = Pose()
p.position.x, p.position.y = tool.pose.position.x - 1.1, tool.pose.position.y + 0.7
p.orientation.z, p.orientation.w = -0.9239, 0.3827  # facing the robot
person.poses.append(p)
goal = copy.deepcopy(tool)
goal.header.frame_id = "odom"
goal.pose.position.x -= 0.3
goal.pose.position.y += 0.2
persons = rospy.Publisher("/omniwbc_safety/persons", PoseArray, queue_size=1)
eq = rospy.Publisher("/omniwbc_controller/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
rospy.sleep(0.5)
eq.publish(goal)
print("ready", flush=True)
now = {}
rospy.Subscriber("/omniwbc_sim/tool_pose", PoseStamped, lambda m: now.update(tool=m.pose.position))
rate = rospy.Rate(10)
k = 0
while not rospy.is_shutdown():
    person.header.stamp = rospy.Time.now()
    persons.publish(person)
    k += 1
    if k % 10 == 0 and "tool" in now:  # the log: where the tool is, once a second
        t = now["tool"]
        print("t %.1f s: tool at %.3f %.3f %.3f" % (rospy.Time.now().to_sec(), t.x, t.y, t.z), flush=True)
    rate.sleep()
EOF
pids+=($!)
for _ in $(seq 600); do grep -q ready "$tmp/publisher.log" && break; sleep 0.2; done
if ! grep -q ready "$tmp/publisher.log"; then
  tail -30 "$tmp/roslaunch.log" "$tmp/publisher.log" >&2
  echo "ros_screenshot: the simulation did not start" >&2
  exit 1
fi
sleep "$wait_s"
mkdir -p "$(dirname "$out")"
ffmpeg -loglevel error -y -f x11grab -video_size "$size" -i "$DISPLAY" -frames:v 1 "$tmp/shot.png"
mv "$tmp/shot.png" "$out"
echo "ros_screenshot: wrote $out"
