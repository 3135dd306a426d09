#!/usr/bin/python3
"""An engine fault: a push far beyond anything the robot can take (10^6 N at
the tool) makes the engine diverge. omniwbc_sim says so with a ROS_ERROR
naming the engine and the fault, stops publishing the robot's state (the
controller's watchdog takes over: "stale joint states"), keeps /clock
running, and never publishes a non-finite value."""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from omniwbc_msgs.msg import ControllerState
from omniwbc_msgs.srv import ApplyWrench, ApplyWrenchRequest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState

from omniwbc_ros_testing import CTL, SIM, Latest, wait_until_running


class Finite:
    """Counts the messages of a topic and those with a non-finite number."""

    def __init__(self, topic, cls, numbers):
        self.count = 0
        self.bad = 0
        self.numbers = numbers
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, m):
        self.count += 1
        if not all(math.isfinite(x) for x in self.numbers(m)):
            self.bad += 1


class EngineFault(unittest.TestCase):
    def test_fault_is_reported_and_nothing_non_finite_is_published(self):
        engine = rospy.get_param(SIM + "/engine", "builtin")
        js = Finite("/joint_states", JointState, lambda m: list(m.position) + list(m.velocity) + list(m.effort))
        odom = Finite("/odom", Odometry, lambda m: [m.pose.pose.position.x, m.pose.pose.position.y,
                                                     m.pose.pose.orientation.z, m.pose.pose.orientation.w,
                                                     m.twist.twist.linear.x, m.twist.twist.linear.y,
                                                     m.twist.twist.angular.z])
        errors = []
        rospy.Subscriber("/rosout", Log, lambda m: errors.append(m.msg)
                         if m.level >= Log.ERROR and m.name == SIM else None, queue_size=100)
        state = Latest(CTL + "/state", ControllerState)
        wait_until_running()
        rospy.sleep(0.5)
        self.assertGreater(js.count, 0)
        rospy.wait_for_service(SIM + "/apply_wrench", timeout=30)
        req = ApplyWrenchRequest()
        req.wrench.force.y = 1e6
        req.duration = 1.0
        self.assertTrue(rospy.ServiceProxy(SIM + "/apply_wrench", ApplyWrench)(req).success)
        t0 = rospy.Time.now()
        while not errors and (rospy.Time.now() - t0).to_sec() < 5.0:
            rospy.sleep(0.05)
        self.assertTrue(errors, "no ROS_ERROR from the sim after the push")
        rospy.loginfo("the sim said: %s", errors[0])
        self.assertIn(f"the {engine} engine", errors[0])
        rospy.sleep(1.0)  # the clock runs on; the state has stopped
        n = js.count
        rospy.sleep(1.0)
        self.assertEqual(js.count, n, "joint states still published after the fault")
        self.assertEqual(js.bad, 0, "a joint state with a non-finite value")
        self.assertEqual(odom.bad, 0, "an odometry message with a non-finite value")
        self.assertTrue(state.msg.safe_output, "the controller did not take its safe output")
        rospy.loginfo("controller: safe output, fault '%s'", state.msg.fault)


if __name__ == "__main__":
    rospy.init_node("test_engine_fault")
    rostest.rosrun("omniwbc_ros", "engine_fault", EngineFault)
