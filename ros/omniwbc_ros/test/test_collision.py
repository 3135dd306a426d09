#!/usr/bin/python3
"""After the contact, end to end (scenarios/safety/collision_stop.yaml; the UR5e
on MuJoCo with ~hit_link, ~hit_point and ~joint_prefix: sim_mujoco_ur5e_collision): while
the tool moves 0.4 m sideways, the simulated robot's elbow link is hit with
60 N for 50 ms (~apply_wrench). The controller's observer, fed the measured
joint torques of joint_states, detects it within 30 ms of simulated time and
names an arm joint on ~state; the stop reaction brings the path clock to rest
(0.25 s at stop_rate 4/s) short of the goal, where the tool stays;
~clear_collision ends it and a new goal is reached. Declared as expected
interaction (~expected_interaction, repeated), a 30 N push at the tool is
estimated (~state.external_wrench) and not detected; not repeated, the
declaration is dropped after ~expected_interaction_timeout."""
import copy
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from omniwbc_msgs.msg import ControllerState, TrajectoryGoal
from omniwbc_msgs.srv import ApplyWrench, ApplyWrenchRequest
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running, wait_until_still


class Collision(unittest.TestCase):
    def test_a_hit_is_detected_stopped_and_cleared_and_a_declared_push_is_not(self):
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        states = []
        rospy.Subscriber(CTL + "/state", ControllerState, states.append, queue_size=1000)
        start = wait_until_running()
        rospy.wait_for_service(SIM + "/apply_wrench", timeout=30)
        push = rospy.ServiceProxy(SIM + "/apply_wrench", ApplyWrench, persistent=True)
        self.assertTrue(push(ApplyWrenchRequest()).success)  # connected: the timed call below is quick
        clear = rospy.ServiceProxy(CTL + "/clear_collision", Trigger)
        goals = rospy.Publisher(CTL + "/trajectory", TrajectoryGoal, queue_size=1, latch=True)
        expected = rospy.Publisher(CTL + "/expected_interaction", Bool, queue_size=1, latch=True)
        rospy.sleep(0.5)
        self.assertFalse(any(s.collision for s in states), "a detection before any contact")
        g = TrajectoryGoal()
        g.header.frame_id = "odom"
        g.pose = copy.deepcopy(start.pose)
        g.pose.position.y += 0.4
        g.duration = 2.5
        g.law = "quintic"
        goals.publish(g)
        rospy.sleep(0.6)
        req = ApplyWrenchRequest()
        req.link = rospy.get_param("~hit_link", "panda_link4")
        req.point.x, req.point.y, req.point.z = rospy.get_param("~hit_point", [0.08, 0.0, 0.0])
        req.wrench.force.y = -60.0
        req.duration = 0.05
        t_push = rospy.Time.now()
        res = push(req)
        self.assertTrue(res.success, res.message)
        t0 = rospy.Time.now()
        while not any(s.collision for s in states) and (rospy.Time.now() - t0).to_sec() < 2.0:
            rospy.sleep(0.01)
        hits = [s for s in states if s.collision]
        self.assertTrue(hits, "the hit was not detected")
        first = hits[0]
        delay = (first.header.stamp - t_push).to_sec()
        # The push starts when the sim takes the call: the delay is at most this.
        rospy.loginfo("hit detected at most %.1f ms after the push, at %s (ratio %.2f), reaction %s",
                      1e3 * delay, first.collision_joint, first.collision_ratio, first.reaction)
        self.assertLess(delay, 0.03)
        prefixes = tuple(rospy.get_param("~joint_prefix", "panda_joint").split(","))  # an arm joint of the robot
        self.assertTrue(first.collision_joint.startswith(prefixes), first.collision_joint)
        self.assertEqual(first.reaction, "stop")
        rospy.sleep(0.5)  # 0.25 s to rest at 4/s
        s = states[-1]
        self.assertTrue(s.collision)
        self.assertEqual(s.time_rate, 0.0)
        rested = copy.deepcopy(tool.msg.pose.position)
        travelled = rested.y - start.pose.position.y
        rospy.loginfo("stopped after %.3f m of 0.4 m", travelled)
        self.assertLess(travelled, 0.3)
        rospy.sleep(0.5)
        self.assertLess(distance(tool.msg.pose.position, rested), 2e-3, "the tool did not stay where it stopped")
        res = clear()
        self.assertTrue(res.success, res.message)
        rospy.sleep(0.1)
        self.assertFalse(states[-1].collision)
        self.assertEqual(states[-1].reaction, "")
        g.duration = 0.0  # the rest of the way, in the shortest time
        goals.publish(g)
        t0 = rospy.Time.now()
        while not states[-1].trajectory_active and (rospy.Time.now() - t0).to_sec() < 2.0:
            rospy.sleep(0.01)
        self.assertTrue(states[-1].trajectory_active, "the goal after the clearing did not start")
        reached = wait_until_still()
        self.assertLess(distance(reached.pose.position, g.pose.position), 5e-3)

        # A person guiding the tool: declared (repeated at 10 Hz, as a guiding node does), estimated,
        # not detected.
        # The node times the declaration in wall time (as its other input timeouts), whatever the sim's
        # clock: so does this test. Returns the wall time of the last message.
        def declare(seconds):
            t_end = time.time() + seconds
            while True:
                expected.publish(Bool(data=True))
                sent = time.time()
                if sent >= t_end:
                    return sent
                time.sleep(0.1)

        declare(0.2)
        n = len(states)
        req = ApplyWrenchRequest()
        req.wrench.force.y = 30.0
        req.duration = 1.0
        self.assertTrue(push(req).success)
        t_last = declare(0.8)
        during = states[n:]
        self.assertTrue(during and all(s.expected_interaction for s in during))
        self.assertFalse(any(s.collision for s in during), "a declared interaction was detected")
        fy = states[-1].external_wrench[1]
        rospy.loginfo("declared push of 30 N estimated as %.1f N", fy)
        self.assertAlmostEqual(fy, 30.0, delta=6.0)
        # The declaration no longer repeated: dropped after ~expected_interaction_timeout (1 s).
        timeout = rospy.get_param(CTL + "/expected_interaction_timeout", 1.0)
        while states[-1].expected_interaction and time.time() - t_last < timeout + 1.0:
            time.sleep(0.01)
        dropped = time.time() - t_last  # wall time since the last message
        rospy.loginfo("the declaration dropped %.2f s after its last message (timeout %.2f s)", dropped, timeout)
        self.assertFalse(states[-1].expected_interaction, "a declaration not repeated still holds")
        self.assertGreater(dropped, timeout - 0.1)


if __name__ == "__main__":
    rospy.init_node("test_collision")
    rostest.rosrun("omniwbc_ros", "collision", Collision)
