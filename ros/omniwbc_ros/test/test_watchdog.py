#!/usr/bin/python3
"""Odometry stops: within the state timeout the controller gives its safe
output (zero base twist, named in ~state), never a NaN; it resumes after."""
import math
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from omniwbc_msgs.msg import ControllerState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool

from omniwbc_ros_testing import CTL, SIM, Latest, wait_until_running


class Watchdog(unittest.TestCase):
    def test_stale_odometry_gives_the_safe_output(self):
        state = Latest(CTL + "/state", ControllerState)
        cmd = Latest(CTL + "/cmd_vel", Twist)
        effort = Latest(CTL + "/arm_effort_command", Float64MultiArray)
        wait_until_running()
        rospy.sleep(0.5)
        self.assertFalse(state.msg.safe_output, state.msg.fault)
        odom = rospy.ServiceProxy(SIM + "/publish_odometry", SetBool)
        rospy.wait_for_service(SIM + "/publish_odometry", timeout=30)
        w0 = time.time()
        odom(False)
        timeout = rospy.get_param(CTL + "/state_timeout", 0.05)
        while not (state.msg.safe_output and state.msg.fault == "stale odometry"):
            # the timeout, the last odometry period, a state message (every 10 ms) and loopback
            self.assertLess(time.time() - w0, timeout + 0.05, "no safe output within the timeout")
            time.sleep(0.002)
        reaction = time.time() - w0
        rospy.loginfo("safe output %.3f s after the odometry stopped (timeout %.3f s)", reaction, timeout)
        time.sleep(0.1)
        self.assertEqual((cmd.msg.linear.x, cmd.msg.linear.y, cmd.msg.angular.z), (0.0, 0.0, 0.0))
        self.assertTrue(all(math.isfinite(t) for t in effort.msg.data))
        # /diagnostics (1 Hz) says it too, as an error naming the stale input.
        deadline = time.time() + 3.0
        level, message = None, ""
        while time.time() < deadline and level != DiagnosticStatus.ERROR:
            for s in rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=5).status:
                if s.name == "omniwbc_controller":
                    level, message = s.level, s.message
        self.assertEqual(level, DiagnosticStatus.ERROR, message)
        self.assertIn("stale odometry", message)
        odom(True)
        time.sleep(0.5)
        self.assertFalse(state.msg.safe_output, state.msg.fault)


if __name__ == "__main__":
    rospy.init_node("test_watchdog")
    rostest.rosrun("omniwbc_ros", "watchdog", Watchdog)
