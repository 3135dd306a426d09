#!/usr/bin/python3
"""A person 0.6 m from the tool while the controller takes it 1 m along x: the
safety node's scaling drops below 1 and the tool moves slower than the path's
nominal speed. A person 1 m from the tool while the robot moves towards them:
every POI's achieved speed (from the measured state) stays under its curve, and
the reported POI velocities match the finite differences of their positions.
The same person given as SPENCER's TrackedPersons slows it as well. What rviz
draws (~markers) while the person is there: the person where they stand, the
threshold circle at its radius around them, and one sphere per POI where the
unit's state puts it, grey when inactive and coloured when active. The
~check service answers per POI."""
import copy
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, Pose, PoseArray, PoseStamped
from omniwbc_msgs.msg import PointOfInterest, SafetyState
from omniwbc_msgs.srv import CheckSafety, CheckSafetyRequest
from spencer_tracking_msgs.msg import TrackedPerson, TrackedPersons
from std_msgs.msg import Float64
from visualization_msgs.msg import Marker, MarkerArray

from omniwbc_ros_testing import CTL, SIM, Latest, distance, wait_until_running, wait_until_still

SAFETY = "/omniwbc_safety"


class Safety(unittest.TestCase):
    def slowed_by_a_person_beside_the_tool(self, topic, kind, to_message, dx):
        """A person 0.6 m beside the tool on `topic` while the tool is sent dx along x."""
        tool = Latest(SIM + "/tool_pose", PoseStamped)
        wait_until_running()
        rospy.sleep(1.2)  # a person of an earlier test is forgotten (~persons_timeout 1 s)
        start = wait_until_still()
        scaling = []
        rospy.Subscriber(SAFETY + "/speed_scaling", Float64, lambda m: scaling.append(m.data), queue_size=100)
        people = rospy.Publisher(topic, kind, queue_size=1)
        p = Pose()
        p.position.x = start.pose.position.x
        p.position.y = start.pose.position.y + 0.6  # 0.6 m beside the tool
        person = to_message(p)
        person.header.frame_id = "odom"
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.x += dx
        pub = rospy.Publisher(CTL + "/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
        rospy.sleep(0.3)
        t0 = rospy.Time.now()
        pub.publish(goal)
        states, marker_arrays = {}, {}  # by stamp, from 1 s after the person came to the end
        t_draw = t0 + rospy.Duration(1.0)
        subs = [rospy.Subscriber(SAFETY + "/state", SafetyState,
                                 lambda m: states.__setitem__(m.header.stamp, m) if m.header.stamp > t_draw else None,
                                 queue_size=100),
                rospy.Subscriber(SAFETY + "/markers", MarkerArray,
                                 lambda m: marker_arrays.__setitem__(m.markers[-1].header.stamp, m)
                                 if len(m.markers) > 1 and m.markers[-1].header.stamp > t_draw else None,
                                 queue_size=100)]
        while (rospy.Time.now() - t0).to_sec() < 3.0:
            person.header.stamp = rospy.Time.now()
            people.publish(person)
            rospy.sleep(0.02)
        for sub in subs:
            sub.unregister()
        states, marker_arrays = dict(states), dict(marker_arrays)  # a callback in flight cannot change them now
        self.check_markers({t: (marker_arrays[t], states[t]) for t in marker_arrays if t in states}, p.position)
        travelled = abs(tool.msg.pose.position.x - start.pose.position.x)
        low = min(scaling) if scaling else 1.0
        rospy.loginfo("%s: min scaling %.3f, tool travelled %.3f m in 3 s", topic, low, travelled)
        self.assertLess(low, 1.0)
        # Unscaled the path (v_max 0.5 m/s, a_max 0.5 m/s^2: a trapezoid of
        # 3 s) has covered the whole 1 m after 3 s; scaled it is behind.
        mean = sum(scaling) / max(1, len(scaling))
        msg = f"min scaling {low:.3f}, mean {mean:.3f}, {len(scaling)} values"
        self.assertLess(travelled, 0.95, msg)
        self.assertGreater(travelled, 0.05, msg)  # slowed, not stopped
        # The person leaves (nothing published for ~persons_timeout): the path runs on to the goal.
        wait_until_still()
        self.assertLess(distance(tool.msg.pose.position, goal.pose.position), 0.01)

    def check_markers(self, drawn, person):
        """The markers of a moment with `person` near the tool against the unit's state of the same
        evaluation (the same stamp): drawn[stamp] = (MarkerArray, SafetyState)."""
        self.assertTrue(drawn, "no ~markers with the ~state of the same evaluation while the person was there")
        active = within = 0
        for markers, state in drawn.values():
            by_ns = {}
            for m in markers.markers:
                if m.action == Marker.ADD:
                    by_ns.setdefault(m.ns, []).append(m)
            self.assertEqual(len(by_ns.get("person", [])), 1, sorted(by_ns))
            at = by_ns["person"][0].pose.position
            self.assertLess(math.hypot(at.x - person.x, at.y - person.y), 1e-6)
            rings = {}
            for ns in ("threshold", "lookahead"):
                self.assertEqual(len(by_ns.get(ns, [])), 1, ns)
                radii = [math.hypot(q.x - person.x, q.y - person.y) for q in by_ns[ns][0].points]
                self.assertGreater(len(radii), 8)
                self.assertLess(max(radii) - min(radii), 1e-6, ns + ": not a circle around the person")
                rings[ns] = min(radii)
            self.assertGreater(rings["lookahead"], rings["threshold"])
            pois = {m.text: m for m in by_ns.get("poi", [])}
            self.assertEqual(sorted(pois), sorted(state.poi_names))
            for i, name in enumerate(state.poi_names):
                m = pois[name]
                self.assertLess(distance(m.pose.position, state.position[i]), 1e-9, name)
                grey = all(abs(c - 0.6) < 1e-3 for c in (m.color.r, m.color.g, m.color.b))
                self.assertEqual(grey, not state.active[i], name + ": grey is for an inactive POI")
                # The ring drawn is the unit's threshold: within it exactly the POIs it says are.
                if abs(state.distance[i] - rings["threshold"]) > 1e-6:
                    self.assertEqual(state.within_threshold[i], state.distance[i] < rings["threshold"], name)
                active += state.active[i]
                within += state.within_threshold[i]
        self.assertGreater(active, 0, "no POI active with a person 0.6 m from the tool")
        self.assertGreater(within, 0, "no POI within the threshold with a person 0.6 m from the tool")
        rospy.loginfo("markers: %d evaluations checked: the person, rings of %.2f and %.2f m, every POI where the "
                      "state puts it, grey exactly when inactive (%d active, %d within)", len(drawn),
                      rings["threshold"], rings["lookahead"], active, within)

    def test_a_person_near_the_tool_slows_the_motion(self):
        def pose_array(p):
            m = PoseArray()
            m.poses.append(p)
            return m
        self.slowed_by_a_person_beside_the_tool(SAFETY + "/persons", PoseArray, pose_array, 1.0)

    def test_a_tracked_person_near_the_tool_slows_the_motion(self):
        """The same with SPENCER's tracker message (spencer_tracking_msgs/TrackedPersons)."""
        def tracked(p):
            m = TrackedPersons()
            t = TrackedPerson()
            t.track_id = 7
            t.is_matched = True
            t.pose.pose = p
            m.tracks.append(t)
            return m
        self.slowed_by_a_person_beside_the_tool(SAFETY + "/tracked_persons", TrackedPersons, tracked, -1.0)

    def test_achieved_speeds_stay_under_their_curves(self):
        wait_until_running()
        start = wait_until_still()
        states = []
        rospy.Subscriber(SAFETY + "/state", SafetyState, states.append, queue_size=1000)
        people = rospy.Publisher(SAFETY + "/persons", PoseArray, queue_size=1)
        person = PoseArray()
        person.header.frame_id = "odom"
        p = Pose()
        # The arm reaches out behind the base (-x): the person stands 1 m further
        # out, and the whole robot moves 0.5 m towards them.
        p.position.x = start.pose.position.x - 1.0
        p.position.y = start.pose.position.y
        person.poses.append(p)
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose = copy.deepcopy(start.pose)
        goal.pose.position.x -= 0.5
        pub = rospy.Publisher(CTL + "/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
        t0 = rospy.Time.now()
        while (rospy.Time.now() - t0).to_sec() < 0.5:  # the person is seen before the motion
            person.header.stamp = rospy.Time.now()
            people.publish(person)
            rospy.sleep(0.02)
        del states[:]
        pub.publish(goal)
        while (rospy.Time.now() - t0).to_sec() < 6.0:
            person.header.stamp = rospy.Time.now()
            people.publish(person)
            rospy.sleep(0.02)
        seen = [s for s in states if s.persons > 0]
        self.assertGreater(len(seen), 100)
        self.assertLess(min(s.scaling for s in seen), 1.0)
        worst, where, near, at = 0.0, "", 0, (0, 0)
        for k, s in enumerate(seen):
            for i, name in enumerate(s.poi_names):
                if s.within_threshold[i] and s.v_safe[i] > 0:
                    near += 1
                    r = s.v_achieved[i] / s.v_safe[i]
                    if r > worst:
                        worst, at = r, (k, i)
                        where = f"{name} at {s.header.stamp.to_sec():.3f} s: {s.v_achieved[i]:.4f} m/s, curve {s.v_safe[i]:.4f}"
        k, i = at
        for s in seen[max(0, k - 8):k + 4]:  # what led there
            rospy.loginfo("%.3f s: scaling %.3f limit %.3f, %s achieved %.3f desired %.3f safe %.3f distance %.2f",
                          s.header.stamp.to_sec(), s.scaling, s.speed_limit, s.poi_names[i], s.v_achieved[i],
                          s.v_desired[i], s.v_safe[i], s.distance[i])
        rospy.loginfo("worst achieved/safe ratio %.3f (%s), %d POI samples within the threshold", worst, where, near)
        self.assertGreater(near, 50, "no POI came within the threshold")
        self.assertLessEqual(worst, 1.0, where)
        # The reported (measured) POI velocity is the derivative of its position:
        # over 0.2 s windows its integral (trapezoids on the states' stamps, which
        # come irregularly under load) is the POI's displacement.
        checked = 0
        for a in range(0, len(seen) - 20, 10):
            w = seen[a:a + 21]
            for i in range(len(w[0].poi_names)):
                moved = [getattr(w[-1].position[i], k) - getattr(w[0].position[i], k) for k in "xyz"]
                integral = [sum(0.5 * (getattr(u.velocity[i], k) + getattr(v.velocity[i], k)) *
                                (v.header.stamp - u.header.stamp).to_sec() for u, v in zip(w, w[1:])) for k in "xyz"]
                length = sum(x * x for x in integral) ** 0.5
                if length > 0.005:
                    err = sum((x - y) ** 2 for x, y in zip(moved, integral)) ** 0.5
                    self.assertLess(err, 0.15 * length + 0.002,
                                    f"{w[0].poi_names[i]}: moved {moved}, integral of the measured velocity {integral}")
                    checked += 1
        self.assertGreater(checked, 10)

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
        # POIs of the request instead of the node's: one on the last arm link.
        own = PointOfInterest(name="probe", link="panda_link7", region="hand", primitive="sphere")
        own.point.z = 0.2
        own.along_motion = True
        req.pois = [own]
        r2 = check(req)
        self.assertTrue(r2.success, r2.message)
        self.assertEqual(r2.poi_names, ["probe"])
        self.assertGreater(r2.reflected_mass[0], 0)
        own.link = "no_such_link"
        bad = check(req)
        self.assertFalse(bad.success)
        self.assertIn("no_such_link", bad.message)
        req.pois = []
        req.q = req.q[:3]
        self.assertFalse(check(req).success)


if __name__ == "__main__":
    rospy.init_node("test_safety")
    rostest.rosrun("omniwbc_ros", "safety", Safety)
