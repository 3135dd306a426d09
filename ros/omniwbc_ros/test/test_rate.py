#!/usr/bin/python3
"""The controller's command rate in wall time (use_sim_time false), as its own
counters and a subscriber see it over 10 s:
- every control period is either run or reported missed: cycles + missed_cycles
  equals the periods elapsed between two ~state stamps (within 0.5 %);
- the cycles run reach at least 95 % of 1 kHz (this machine is shared and its
  kernel not real-time: docs/ros.md);
- every cycle run published its arm command (a subscriber counts them)."""
import unittest

import rospy
import rostest
from omniwbc_msgs.msg import ControllerState
from std_msgs.msg import Float64MultiArray

from omniwbc_ros_testing import CTL, wait_until_running

RATE = 1000.0
WINDOW = 10.0  # s


class Rate(unittest.TestCase):
    def test_command_rate(self):
        commands = [0]
        states = []

        def on_command(_):
            commands[0] += 1

        def on_state(s):
            states.append((s.header.stamp.to_sec(), s.cycles, s.missed_cycles, commands[0], s.cycle_time))

        wait_until_running()
        rospy.Subscriber(CTL + "/arm_effort_command", Float64MultiArray, on_command, queue_size=2000,
                         tcp_nodelay=True)
        rospy.sleep(1.0)  # the command subscription connected
        rospy.Subscriber(CTL + "/state", ControllerState, on_state, queue_size=200, tcp_nodelay=True)
        rospy.sleep(WINDOW)
        self.assertGreater(len(states), 10, "too few ~state messages")
        t0, c0, m0, n0, _ = states[0]
        t1, c1, m1, n1, _ = states[-1]
        dt = t1 - t0
        periods = dt * RATE
        ran, missed, received = c1 - c0, m1 - m0, n1 - n0
        cycle_times = sorted(s[4] for s in states)
        rospy.loginfo("rate: %.3f s, %.0f periods: %d cycles (%.1f Hz), %d missed, %d commands received; "
                      "cycle time median %.1f us, max %.1f us", dt, periods, ran, ran / dt, missed, received,
                      1e6 * cycle_times[len(cycle_times) // 2], 1e6 * cycle_times[-1])
        self.assertGreater(dt, 0.8 * WINDOW, "the ~state stamps do not span the window")
        self.assertLess(abs(ran + missed - periods), 0.005 * periods + 2,
                        "cycles + missed cycles differ from the periods elapsed")
        self.assertGreaterEqual(ran / dt, 0.95 * RATE, "fewer than 95 % of the control cycles ran")
        self.assertLess(abs(received - ran), 0.01 * ran + 20, "commands received differ from the cycles run")


if __name__ == "__main__":
    rospy.init_node("test_rate")
    rostest.rosrun("omniwbc_ros", "rate", Rate)
