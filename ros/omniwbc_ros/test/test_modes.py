#!/usr/bin/python3
"""Live reconfiguration of the controller, as a user does it: through
dynamic_reconfigure the mode switches whole -> arm -> base -> whole under a
20 N push without a jump in the arm torques or the base command, the
stiffness changes to franka's translational_stiffness; a ~trajectory goal
with a duration arrives on time; /diagnostics reports the node."""
import copy
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Wrench
from omniwbc_msgs.msg import ControllerState, TrajectoryGoal
from omniwbc_msgs.srv import ApplyWrench, ApplyWrenchRequest, SetStiffness, SetStiffnessRequest

from omniwbc_ros_testing import CTL, SIM, Latest, wait_until_running, wait_until_still


class Modes(unittest.TestCase):
    def test_a_mode_switches_without_a_jump(self):
        wait_until_still(timeout=60)
        state = Latest(CTL + "/state", ControllerState)
        samples, modes, safe = [], set(), []

        def watch(m):  # ~state every cycle here (sim_modes.test): the commands with their cycle count
            modes.add(m.mode)
            samples.append((m.cycles, list(m.tau), list(m.base_velocity)))
            if m.safe_output:
                safe.append(m.fault)
        rospy.Subscriber(CTL + "/state", ControllerState, watch, queue_size=5000)
        rospy.wait_for_service(SIM + "/apply_wrench", timeout=30)
        push = ApplyWrenchRequest()
        push.wrench = Wrench()
        push.wrench.force.y = 20.0
        push.duration = 30.0
        self.assertTrue(rospy.ServiceProxy(SIM + "/apply_wrench", ApplyWrench)(push).success)
        rospy.sleep(2.0)
        client = dynamic_reconfigure.client.Client(CTL, timeout=30)
        switched = []
        for name, value in (("arm", 1), ("base", 0), ("whole", 2)):
            switched.append((name, state.msg.cycles))
            client.update_configuration({"mode": value})
            t0 = rospy.Time.now()
            while state.msg.mode != name and (rospy.Time.now() - t0).to_sec() < 2.0:
                rospy.sleep(0.01)
            self.assertEqual(state.msg.mode, name)
            rospy.sleep(1.5)  # the blend (0.5 s) and after
        self.assertEqual(safe, [], "safe output during the switches")
        self.assertEqual(modes, {"whole", "arm", "base"})
        self.assertGreater(len(samples), 2000)
        # Per control cycle (a state message may be missed: the change is
        # divided by the cycles between two): the torque-rate limit allows
        # 1 N m per cycle, the blend adds at most 1.5 / 500 of the gap between
        # the two laws; an instant switch jumps by about 20 N m (library test).
        worst, at, dtwist = 0.0, 0, 0.0
        for (c0, t0_, b0), (c1, t1, b1) in zip(samples, samples[1:]):
            n = c1 - c0
            if n <= 0:
                continue
            step = max(abs(a - b) for a, b in zip(t0_, t1)) / n
            if step > worst:
                worst, at = step, c1
            dtwist = max(dtwist, max(abs(a - b) for a, b in zip(b0, b1)) / n)
        where = "largest torque change per cycle %.3f N m at cycle %d; switches at cycles %s" % (worst, at, switched)
        rospy.loginfo(where)
        rospy.loginfo("largest base command change per cycle %.4f", dtwist)
        self.assertLess(worst, 1.5, where)
        self.assertLess(dtwist, 0.01)

    def test_b_stiffness_through_dynamic_reconfigure(self):
        wait_until_running()
        client = dynamic_reconfigure.client.Client(CTL, timeout=30)
        client.update_configuration({"translational_stiffness": 400.0, "rotational_stiffness": 30.0})
        rospy.sleep(0.3)
        s = rospy.wait_for_message(CTL + "/state", ControllerState, timeout=10)
        self.assertAlmostEqual(s.stiffness[0], 400.0)
        self.assertAlmostEqual(s.stiffness[14], 400.0)
        self.assertAlmostEqual(s.stiffness[35], 30.0)
        # The service: the diagonal form, and a refusal that says why.
        rospy.wait_for_service(CTL + "/set_stiffness", timeout=10)
        set_k = rospy.ServiceProxy(CTL + "/set_stiffness", SetStiffness)
        r = set_k(SetStiffnessRequest(diagonal=[300, 310, 320, 20, 21, 22]))
        self.assertTrue(r.success, r.message)
        rospy.sleep(0.3)
        s = rospy.wait_for_message(CTL + "/state", ControllerState, timeout=10)
        self.assertEqual([s.stiffness[7 * i] for i in range(6)], [300, 310, 320, 20, 21, 22])
        bad = set_k(SetStiffnessRequest(diagonal=[300, -1, 320, 20, 21, 22]))
        self.assertFalse(bad.success)
        self.assertIn("SPD", bad.message)

    def test_c_trajectory_with_a_duration_arrives_on_time(self):
        start = wait_until_still(timeout=60)
        goal = TrajectoryGoal()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.z -= 0.15
        goal.duration = 3.0
        goal.law = "quintic"
        seen = []
        rospy.Subscriber(CTL + "/state", ControllerState, lambda m: seen.append(m), queue_size=1000)
        pub = rospy.Publisher(CTL + "/trajectory", TrajectoryGoal, queue_size=1, latch=True)
        rospy.sleep(0.3)
        pub.publish(goal)
        rospy.sleep(5.0)
        # In the controller's own time (cycles of 1 ms): the simulated clock may
        # run a little slower than the wall clock the controller runs on.
        active = [m.cycles for m in seen if m.trajectory_active]
        self.assertTrue(active, "the goal was not taken")
        took = (active[-1] - active[0]) * 1e-3
        rospy.loginfo("the path ran for %.3f s of controller time (duration 3 s)", took)
        self.assertAlmostEqual(took, 3.0, delta=0.025)  # two state periods (10 ms each) and a cycle
        tool = seen[-1].tool_pose.position
        self.assertLess(abs(tool.z - goal.pose.position.z), 2e-3)

    def test_d_diagnostics_report_the_controller(self):
        wait_until_running()
        t0 = rospy.Time.now()
        while (rospy.Time.now() - t0).to_sec() < 5.0:
            a = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=10)
            for s in a.status:
                if s.name == "omniwbc_controller":
                    self.assertEqual(s.level, DiagnosticStatus.OK, s.message)
                    keys = {kv.key for kv in s.values}
                    self.assertTrue({"mode", "status", "missed cycles"} <= keys)
                    return
        self.fail("no omniwbc_controller status on /diagnostics")


if __name__ == "__main__":
    rospy.init_node("test_modes")
    rostest.rosrun("omniwbc_ros", "modes", Modes)
