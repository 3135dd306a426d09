#!/usr/bin/python3
"""What a user sees in rviz is right: the TF odom -> tool link, through
robot_state_publisher (the URDF `omniwbc export urdf --floating-base` wrote)
and the sim's odom -> chassis, equals the sim's ~tool_pose (the library's
kinematics of the true state) within 1 mm and 1 mrad at rest and once the base
and the arm moved to an equilibrium pose 0.3 m away (and within 2 cm, 50 mrad
while they move: interpolation between robot_state_publisher's messages)."""
import copy
import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running

TOL_P = 1e-3  # m
TOL_R = 1e-3  # rad


def angle_between(a, b):
    """Rotation angle between two unit quaternions (geometry_msgs)."""
    dot = abs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w)
    return 2.0 * math.acos(min(1.0, dot))


class Tf(unittest.TestCase):
    def setUp(self):
        self.tool_frame = rospy.get_param("~tool_frame")
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.tool = Latest(SIM + "/tool_pose", PoseStamped)

    def errors(self, truth):
        """Position and rotation error of the TF odom -> tool at the stamp of a true tool pose."""
        t = self.buffer.lookup_transform("odom", self.tool_frame, truth.header.stamp, rospy.Duration(2.0))
        p = t.transform.translation
        return distance(p, truth.pose.position), angle_between(t.transform.rotation, truth.pose.orientation)

    def check(self, what, seconds, until=None, tol_p=TOL_P, tol_r=TOL_R):
        """Samples the true tool pose for `seconds` (or until `until()`); every sample within tolerance."""
        worst_p = worst_r = 0.0
        n = 0
        t0 = rospy.Time.now()
        while not rospy.is_shutdown() and (rospy.Time.now() - t0).to_sec() < seconds:
            truth = copy.deepcopy(self.tool.msg)
            ep, er = self.errors(truth)
            worst_p, worst_r, n = max(worst_p, ep), max(worst_r, er), n + 1
            if until is not None and until():
                break
            rospy.sleep(0.05)
        rospy.loginfo("%s: %d samples, TF vs true tool pose at most %.2e m, %.2e rad", what, n, worst_p, worst_r)
        self.assertGreater(n, 5, what + ": too few samples")
        self.assertLess(worst_p, tol_p, what + ": TF position off the true tool pose")
        self.assertLess(worst_r, tol_r, what + ": TF orientation off the true tool pose")

    def wait_until_still(self, timeout=15.0):
        """The tool moved less than 0.1 mm in 0.5 s (the arm settles after the start and the motion)."""
        t0 = rospy.Time.now()
        while not rospy.is_shutdown() and (rospy.Time.now() - t0).to_sec() < timeout:
            before = copy.deepcopy(self.tool.msg.pose.position)
            rospy.sleep(0.5)
            if distance(before, self.tool.msg.pose.position) < 1e-4:
                return
        self.fail("the tool did not come to rest")

    def test_tool_link_tf_is_the_true_tool_pose(self):
        wait_until_running()
        self.wait_until_still()
        start = copy.deepcopy(self.tool.msg)
        self.check("at rest", 1.0)
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.x += 0.24
        goal.pose.position.y += 0.18  # 0.3 m away: the base and the arm move
        pub = rospy.Publisher(CTL + "/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
        rospy.sleep(0.2)
        pub.publish(goal)
        # While moving, tf2 interpolates each link between two robot_state_publisher
        # messages (1 kHz in sim_tf.test: 0.1 mm measured; several mm when a loaded
        # machine makes it drop some): only a gross error fails here.
        self.check("moving", 15.0, until=lambda: distance(self.tool.msg.pose.position, goal.pose.position) < 1e-3,
                   tol_p=0.02, tol_r=0.05)
        moved = distance(self.tool.msg.pose.position, start.pose.position)
        self.assertGreater(moved, 0.29, "the tool did not move to the goal")
        self.wait_until_still()
        self.check("after the motion", 1.0)


if __name__ == "__main__":
    rospy.init_node("test_tf")
    rostest.rosrun("omniwbc_ros", "tf", Tf)
