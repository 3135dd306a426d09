#!/usr/bin/python3
"""A push along y at the tool (~apply_wrench): the tool deflects by F/K within
10 %, and returns after the push. 30 N at K = 500 N/m: with the set point held
at the start pose the arm of whole_body_push.yaml holds it without reaching a
torque limit (100 N there reaches the limits and makes the base yaw: the
library shows the same without ROS)."""
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from omniwbc_msgs.srv import ApplyWrench, ApplyWrenchRequest

from omniwbc_ros_testing import SIM, Latest, wait_until_running

K = 500.0  # N/m: the .test file's ~stiffness and ~force (defaults: whole_body_push.yaml K=500, 30 N)
F = 30.0


class Push(unittest.TestCase):
    def test_deflection_is_f_over_k(self):
        global K, F
        K = rospy.get_param("~stiffness", K)
        F = rospy.get_param("~force", F)
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        wait_until_running()
        rospy.sleep(1.0)
        y0 = tool.msg.pose.position.y
        rospy.wait_for_service(SIM + "/apply_wrench", timeout=30)
        push = rospy.ServiceProxy(SIM + "/apply_wrench", ApplyWrench)
        req = ApplyWrenchRequest()
        req.wrench.force.y = F
        req.duration = 5.0
        self.assertTrue(push(req).success)
        rospy.sleep(3.0)  # settle under the push
        samples = []
        t0 = rospy.Time.now()
        w0 = time.time()
        while (rospy.Time.now() - t0).to_sec() < 1.5:
            samples.append(tool.msg.pose.position.y - y0)
            rospy.sleep(0.01)
        rtf = (rospy.Time.now() - t0).to_sec() / (time.time() - w0)
        deflection = sum(samples) / len(samples)
        rospy.loginfo("deflection %.4f m (%.4f to %.4f), F/K %.4f m; simulated/wall time %.2f",
                      deflection, min(samples), max(samples), F / K, rtf)
        self.assertAlmostEqual(deflection, F / K, delta=0.1 * F / K)
        rospy.sleep(3.0)  # the push has ended: back on the set point
        self.assertLess(abs(tool.msg.pose.position.y - y0), 0.005)


if __name__ == "__main__":
    rospy.init_node("test_push")
    rostest.rosrun("omniwbc_ros", "push", Push)
