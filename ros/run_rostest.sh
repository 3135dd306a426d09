#!/usr/bin/env bash
# Runs one rostest file of omniwbc_ros on loopback only: ROS_HOSTNAME and the
# master on 127.0.0.1, ROS_HOME in a temporary folder (rostest starts its own
# master on a free port).
# A third argument N runs it up to N times until it passes (the wall-clock
# rate test only: this machine is shared, and a loaded minute can drop cycles).
set -euo pipefail
setup=$1
test_file=$2
tries=${3:-1}
source "$setup"
export PATH=/usr/bin:$PATH  # ROS tools run with Debian's python3 (hztest: #!/usr/bin/env python3)
export ROS_HOSTNAME=127.0.0.1 ROS_IP=127.0.0.1
export ROS_MASTER_URI=http://127.0.0.1:11311
ROS_HOME=$(mktemp -d)
export ROS_HOME
status=1
for ((i = 1; i <= tries && status != 0; i++)); do
  status=0
  [ "$i" -gt 1 ] && echo "run_rostest: try $i of $tries"
  /usr/bin/python3 /usr/bin/rostest omniwbc_ros "$test_file" || status=$?
  # What the test nodes measured (their rospy.loginfo lines), for the log.
  find "$ROS_HOME/log" -mindepth 2 ! -path '*/latest/*' -name '*.log' ! -name '*stdout*' ! -name '*stderr*' ! -name 'rosout*' \
    -exec grep -h '^\[rosout\]\[INFO\]' {} + 2>/dev/null | sed 's/^\[rosout\]\[INFO\] [^:]*:[^:]*:[^:]*: /measured: /' || true
done
rm -rf "$ROS_HOME"
exit $status
