#!/usr/bin/python3
"""The controller's command rate in wall time (use_sim_time false), as its own
counters and a subscriber see it over 10 s:
- every control period is either run or reported missed: cycles + missed_cycles
  equals the periods elapsed between two ~state stamps (within 0.5 %);
- the command rate is 1 kHz +- 1 %: the cycles run (one command each) reach at
  least 99 % of the periods, less the share of CPU time the hypervisor stole
  from this virtual machine meanwhile (/proc/stat; measured up to 36 % on
  2026-12-17, when 78 % of the periods ran; docs/ros.md), and never more than
  101 % (a timer that ran early or twice);
- what hztest would measure, on the command topic itself: the arm effort
  commands a subscriber receives, counted over the same window by
  omniwbc_rate_probe (C++: a Python subscriber of the 1 kHz commands takes 70 %
  of a core here and itself starves the nodes it measures), 1 kHz +- 1 % (less
  the steal), and no gap between two commands longer than 50 ms."""
import unittest

import rospy
import rostest
from omniwbc_msgs.msg import ControllerState
from std_msgs.msg import Float64MultiArray

from omniwbc_ros_testing import CTL, wait_until_running

RATE = 1000.0
WINDOW = 10.0  # s


def cpu_times():
    """(steal, total) jiffies of all CPUs (/proc/stat): the time the hypervisor
    ran something else while this machine's CPUs wanted to run."""
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:9]]
    return fields[7], sum(fields)


class Rate(unittest.TestCase):
    def test_command_rate(self):
        states = []

        def on_state(s):
            states.append((s.header.stamp.to_sec(), s.cycles, s.missed_cycles, s.cycle_time))

        counts = []  # the probe's reports: (seconds since its first command, commands since, largest gap)

        def on_count(c):
            counts.append(tuple(c.data))

        wait_until_running()
        rospy.sleep(1.0)  # past the start
        rospy.Subscriber(CTL + "/state", ControllerState, on_state, queue_size=200, tcp_nodelay=True)
        rospy.Subscriber("/omniwbc_rate_probe/count", Float64MultiArray, on_count, queue_size=100)
        steal0, total0 = cpu_times()
        rospy.sleep(WINDOW)
        steal1, total1 = cpu_times()
        steal = (steal1 - steal0) / max(1, total1 - total0)
        self.assertGreater(len(states), 10, "too few ~state messages")
        t0, c0, m0, _ = states[0]
        t1, c1, m1, _ = states[-1]
        dt = t1 - t0
        periods = dt * RATE
        ran, missed = c1 - c0, m1 - m0
        cycle_times = sorted(s[3] for s in states)
        rospy.loginfo("rate: %.3f s, %.0f periods: %d cycles (%.1f Hz), %d missed; "
                      "cycle time median %.1f us, max %.1f us; CPU steal %.1f %%", dt, periods, ran, ran / dt, missed,
                      1e6 * cycle_times[len(cycle_times) // 2], 1e6 * cycle_times[-1], 100 * steal)
        self.assertGreater(dt, 0.8 * WINDOW, "the ~state stamps do not span the window")
        self.assertLess(abs(ran + missed - periods), 0.005 * periods + 2,
                        "cycles + missed cycles differ from the periods elapsed")
        # The hypervisor's steal is time no process of this machine ran: the
        # cycles the node itself misses stay under 1 % of the periods beyond it.
        self.assertGreaterEqual(ran / periods, 0.99 - steal,
                                "fewer than 99 % of the control cycles ran (less the CPU steal)")
        self.assertLessEqual(ran / periods, 1.01, "more than 101 % of the control cycles ran")
        # The command topic as a subscriber receives it (hztest's measure).
        self.assertGreater(len(counts), 10, "too few reports of omniwbc_rate_probe")
        (e0, n0, _), (e1, n1, _) = counts[0], counts[-1]
        received = (n1 - n0) / (e1 - e0)
        gap = max(c[2] for c in counts[1:])  # the gaps within the window (each report's since the one before)
        rospy.loginfo("rate: %.0f arm effort commands received in %.3f s (%.1f Hz), largest gap %.1f ms",
                      n1 - n0, e1 - e0, received, 1e3 * gap)
        self.assertGreater(e1 - e0, 0.8 * WINDOW, "the probe's reports do not span the window")
        self.assertGreaterEqual(received / RATE, 0.99 - steal, "the commands arrive below 1 kHz - 1 % (less the CPU steal)")
        self.assertLessEqual(received / RATE, 1.01, "the commands arrive above 1 kHz + 1 %")
        self.assertLess(gap, 0.05, "a gap of more than 50 ms between two commands")


if __name__ == "__main__":
    rospy.init_node("test_rate")
    rostest.rosrun("omniwbc_ros", "rate", Rate)
