#!/usr/bin/python3
"""An equilibrium pose 1 m away: the tool is on it within 1 mm, and stays
there for 1 s, within 10 s of simulated time (the controller takes it along
the library's trajectory)."""
import copy
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running


class Equilibrium(unittest.TestCase):
    def test_reaches_a_pose_1_m_away(self):
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        mujoco_tool = Latest(SIM + "/mujoco_tool_pose", PoseStamped)  # with ~engine mujoco only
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
        while not rospy.is_shutdown() and (rospy.Time.now() - t0).to_sec() < 11.0:
            near = tool.msg is not None and distance(tool.msg.pose.position, goal.pose.position) < 1e-3
            if near and reached is None:
                reached = (rospy.Time.now() - t0).to_sec()
            elif not near:
                reached = None
            if reached is not None and (rospy.Time.now() - t0).to_sec() - reached >= 1.0:
                break
            rospy.sleep(0.01)
        if reached is not None and (rospy.Time.now() - t0).to_sec() - reached < 1.0:
            reached = None  # within 1 mm at the end but not for 1 s
        err = distance(tool.msg.pose.position, goal.pose.position)
        rospy.loginfo("error at the end %.2e m (t = %.2f s)", err, (rospy.Time.now() - t0).to_sec())
        if mujoco_tool.msg is not None:  # MuJoCo's own tool site: with the chassis' settled height and tilt
            rospy.loginfo("error of MuJoCo's tool site %.2e m",
                          distance(mujoco_tool.msg.pose.position, goal.pose.position))
        self.assertIsNotNone(reached, f"not within 1 mm for 1 s (error now {err:.4f} m)")
        self.assertLessEqual(reached, 10.0, "within 1 mm only after 10 s of simulated time")
        rospy.loginfo("reached the pose 1 m away within 1 mm after %.2f s", reached)


if __name__ == "__main__":
    rospy.init_node("test_equilibrium")
    rostest.rosrun("omniwbc_ros", "equilibrium", Equilibrium)
