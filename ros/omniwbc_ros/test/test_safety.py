#!/usr/bin/python3
"""A person 0.6 m from the tool while the controller takes it 1 m along x: the
safety node's scaling drops below 1 and the tool moves slower than the path's
nominal speed; the ~check service answers per POI."""
import copy
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, Pose, PoseArray, PoseStamped
from omniwbc_msgs.srv import CheckSafety, CheckSafetyRequest
from std_msgs.msg import Float64

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running

SAFETY = "/omniwbc_safety"


class Safety(unittest.TestCase):
    def test_a_person_near_the_tool_slows_the_motion(self):
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        start = wait_until_running()
        scaling = []
        rospy.Subscriber(SAFETY + "/speed_scaling", Float64, lambda m: scaling.append(m.data), queue_size=100)
        people = rospy.Publisher(SAFETY + "/persons", PoseArray, queue_size=1)
        person = PoseArray()
        person.header.frame_id = "odom"
        p = Pose()
        p.position.x = start.pose.position.x
        p.position.y = start.pose.position.y + 0.6  # 0.6 m beside the tool
        person.poses.append(p)
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.x += 1.0
        pub = rospy.Publisher(CTL + "/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
        rospy.sleep(0.3)
        t0 = rospy.Time.now()
        pub.publish(goal)
        while (rospy.Time.now() - t0).to_sec() < 3.0:
            person.header.stamp = rospy.Time.now()
            people.publish(person)
            rospy.sleep(0.02)
        travelled = tool.msg.pose.position.x - start.pose.position.x
        low = min(scaling) if scaling else 1.0
        rospy.loginfo("min scaling %.3f, tool travelled %.3f m in 3 s", low, travelled)
        self.assertLess(low, 1.0)
        # Unscaled the path (v_max 0.5 m/s, a_max 0.5 m/s^2: a trapezoid of
        # 3 s) has covered the whole 1 m after 3 s; scaled it is behind.
        mean = sum(scaling) / max(1, len(scaling))
        msg = f"min scaling {low:.3f}, mean {mean:.3f}, {len(scaling)} values"
        self.assertLess(travelled, 0.95, msg)
        self.assertGreater(travelled, 0.3, msg)

    def test_check_service_answers_per_poi(self):
        wait_until_running()
        rospy.wait_for_service(SAFETY + "/check", timeout=30)
        check = rospy.ServiceProxy(SAFETY + "/check", CheckSafety)
        req = CheckSafetyRequest()
        req.q = [0, 0, 0, 0, -0.6, 0, -2.2, 0, 1.6, 0.8]
        req.twist = [0.5, 0, 0, 0, 0, 0]
        req.moving = "both"
        req.humans = [Point(-0.2, 0.8, 1.0)]
        r = check(req)
        self.assertTrue(r.success, r.message)
        self.assertLess(r.scaling, 1.0)
        self.assertEqual(len(r.poi_names), len(r.reflected_mass))
        self.assertTrue(all(m > 0 for m, a in zip(r.reflected_mass, r.active) if a))
        req.q = req.q[:3]
        self.assertFalse(check(req).success)


if __name__ == "__main__":
    rospy.init_node("test_safety")
    rostest.rosrun("omniwbc_ros", "safety", Safety)
