#!/usr/bin/env bash
# The ROS controller node's latency on loopback (docs/ros.md, "Latency"): a
# master, omniwbc_controller with ~trigger:=joint_states and the latency client
# that feeds it joint states at 1 kHz for DURATION s (default 60) and times each
# command. Usage: scripts/ros_latency.sh [build-dir] [duration-s]
# Prints a Markdown table. A benchmark: it reports, it does not pass or fail.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
duration=${2:-60}
source "$build/ros/setup.sh"
export PATH=/usr/bin:$PATH ROS_HOSTNAME=127.0.0.1 ROS_IP=127.0.0.1
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port
ROS_HOME=$(mktemp -d)
export ROS_HOME
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$ROS_HOME"
}
trap cleanup EXIT
roscore -p "$port" >"$ROS_HOME/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
scenario=$here/scenarios/thesis/whole_body.yaml
bin=$build/ros/share/omniwbc_ros/bin  # Debian has no rosrun
"$bin/omniwbc_controller" __name:=omniwbc_controller _scenario:="$scenario" _trigger:=joint_states _state_every:=1 >"$ROS_HOME/controller.log" 2>&1 &
pids+=($!)
"$bin/omniwbc_ros_latency" _scenario:="$scenario" _duration:="$duration" \
  arm_effort_command:=/omniwbc_controller/arm_effort_command controller_state:=/omniwbc_controller/state
grep -h "missed\|FATAL\|ERROR" "$ROS_HOME/controller.log" || true
