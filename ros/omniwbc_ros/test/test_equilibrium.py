#!/usr/bin/python3
"""An equilibrium pose 1 m away: the tool is on it within 1 mm within 10 s of
simulated time (the controller takes it along the library's trajectory)."""
import copy
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running


class Equilibrium(unittest.TestCase):
    def test_reaches_a_pose_1_m_away(self):
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        start = wait_until_running()
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.x += 0.8
        goal.pose.position.y += 0.6  # 1 m away in the plane
        pub = rospy.Publisher(CTL + "/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
        rospy.sleep(0.2)
        pub.publish(goal)
        t0 = rospy.Time.now()
        reached = None
        while not rospy.is_shutdown() and (rospy.Time.now() - t0).to_sec() < 10.0:
            if tool.msg is not None and distance(tool.msg.pose.position, goal.pose.position) < 1e-3:
                reached = (rospy.Time.now() - t0).to_sec()
                break
            rospy.sleep(0.01)
        err = distance(tool.msg.pose.position, goal.pose.position)
        self.assertIsNotNone(reached, f"error after 10 s of simulated time: {err:.4f} m")
        rospy.loginfo("reached the pose 1 m away within 1 mm after %.2f s", reached)


if __name__ == "__main__":
    rospy.init_node("test_equilibrium")
    rostest.rosrun("omniwbc_ros", "equilibrium", Equilibrium)
