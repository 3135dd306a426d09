"""Helpers of the omniwbc_ros end-to-end tests (rostest, loopback only)."""
import math

import rospy
from geometry_msgs.msg import PoseStamped
from omniwbc_msgs.msg import ControllerState

SIM = "/omniwbc_sim"
CTL = "/omniwbc_controller"


class Latest:
    """The last message of a topic."""

    def __init__(self, topic, cls):
        self.msg = None
        self.count = 0
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=50)

    def _cb(self, m):
        self.msg = m
        self.count += 1


def wait_until_running(timeout=60.0):
    """The controller has started (publishes its state) and the sim runs."""
    rospy.wait_for_message(CTL + "/state", ControllerState, timeout=timeout)
    return rospy.wait_for_message(SIM + "/tool_pose", PoseStamped, timeout=timeout)


def wait_until_still(timeout=30.0):
    """No path is running and the tool has settled (set point reached)."""
    t0 = rospy.Time.now()
    while not rospy.is_shutdown() and (rospy.Time.now() - t0).to_sec() < timeout:
        s = rospy.wait_for_message(CTL + "/state", ControllerState, timeout=timeout)
        if not s.trajectory_active and max(abs(e) for e in s.pose_error[:3]) < 2e-3:
            return rospy.wait_for_message(SIM + "/tool_pose", PoseStamped, timeout=timeout)
        rospy.sleep(0.05)
    raise AssertionError("the controller did not come to rest")


def distance(a, b):
    return math.sqrt((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2)


