// The controller node's cycle without a ROS master (ControllerAdapter): after
// start-up the inputs and the cycle allocate nothing, with a path running, a
// mode switch blending and the watchdog's safe output; the commands are never
// NaN; stale and bad inputs give the documented safe output, named.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include <spencer_tracking_msgs/TrackedPersons.h>

#include "controller_adapter.hpp"
#include "controller_outputs.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc::ros_adapter {
namespace {

struct Robot {
  Scenario sc;
  sensor_msgs::JointState js;
  nav_msgs::Odometry odom;
  explicit Robot(const char* scenario = OMNIWBC_SOURCE_DIR "/scenarios/thesis/whole_body.yaml")
      : sc(loadScenarios(scenario).front()) {
    ros::Time::init();  // rosconsole's throttled warnings read the clock
    const Model& m = *sc.model;
    js.name.assign(m.joint_names.begin() + m.n_base, m.joint_names.end());
    for (int j = 0; j < m.armDofs(); ++j) {
      js.position.push_back(sc.q0[m.n_base + j]);
      js.velocity.push_back(0.0);
    }
    odom.pose.pose.position.x = sc.q0[0];
    odom.pose.pose.position.y = sc.q0[1];
    odom.pose.pose.orientation.z = std::sin(sc.q0[2] / 2);
    odom.pose.pose.orientation.w = std::cos(sc.q0[2] / 2);
  }
};

bool finite(const std_msgs::Float64MultiArray& a) {
  for (double v : a.data)
    if (!std::isfinite(v)) return false;
  return true;
}

TEST(ControllerAdapter, CycleIsAllocationFreeThroughAPathAModeSwitchAndTheWatchdog) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  EXPECT_FALSE(a.cycle(ros::WallTime::now()));  // no state yet: no command
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(1.0));
  geometry_msgs::PoseStamped goal;
  goal.pose = a.state().tool_pose;
  goal.pose.position.x += 0.3;
  ASSERT_EQ(a.equilibrium(goal), "");
  std::size_t allocations = 0;
  bool saw_blend = false, saw_safe = false;
  for (int k = 0; k < 3000; ++k) {
    test::AllocationScope scope;
    const ros::WallTime t = ros::WallTime::now();
    if (k < 2500) {  // then the inputs go stale
      a.jointStates(r.js);
      a.odometry(r.odom);
    }
    if (k == 1000) EXPECT_EQ(a.setMode(Bodies::Arm), "");
    a.cycle(k < 2500 ? t : t + ros::WallDuration(1.0));
    if (a.stateDue()) a.fillState(ros::Time(1.0 + k * 1e-3));
    allocations += scope.count();
    saw_blend = saw_blend || a.controller().blending();
    saw_safe = saw_safe || a.state().safe_output;
    ASSERT_TRUE(finite(a.effort()) && finite(a.wheelSpeeds())) << "cycle " << k;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(saw_blend);
  EXPECT_TRUE(saw_safe);
  EXPECT_EQ(a.state().fault, "stale joint states");
  EXPECT_EQ(a.state().mode, "arm");
}

TEST(ControllerAdapter, BadInputIsRefusedWithAReasonAndNeverReachesTheCommands) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  geometry_msgs::PoseStamped goal;
  goal.pose.orientation.w = 1.0;
  EXPECT_EQ(a.equilibrium(goal), "no robot state yet");
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  goal.pose.orientation.w = 0.5;  // not a unit quaternion
  EXPECT_NE(a.equilibrium(goal).find("unit quaternion"), std::string::npos);
  omniwbc_msgs::TrajectoryGoal g;
  g.pose.orientation.w = 1.0;
  g.law = "cubic";
  EXPECT_NE(a.trajectory(g).find("trapezoid, quintic"), std::string::npos);
  g.law = "quintic";
  g.duration = -1;
  EXPECT_NE(a.trajectory(g).find("duration"), std::string::npos);
  geometry_msgs::WrenchStamped w;
  w.wrench.force.x = std::nan("");
  EXPECT_EQ(a.externalWrench(w, ros::WallTime::now()), "a non-finite entry");
  w.wrench.force.x = 1;
  w.header.frame_id = "panda_hand";
  EXPECT_NE(a.externalWrench(w, ros::WallTime::now()).find("odom"), std::string::npos);
  Mat6 K = Mat6::Identity();
  K(0, 0) = -1;
  EXPECT_NE(a.setStiffness(K), "");
  // A NaN joint state is dropped: the last good state stays, then goes stale.
  sensor_msgs::JointState bad = r.js;
  bad.position[2] = std::nan("");
  a.jointStates(bad);
  a.cycle(ros::WallTime::now() + ros::WallDuration(0.2));
  a.fillState(ros::Time(2.0));
  EXPECT_TRUE(a.state().safe_output);
  EXPECT_EQ(a.state().fault, "stale joint states");
  EXPECT_TRUE(finite(a.effort()));
  EXPECT_EQ(a.cmdVel().linear.x, 0.0);
  EXPECT_EQ(a.cmdVel().linear.y, 0.0);
  EXPECT_EQ(a.cmdVel().angular.z, 0.0);
}

TEST(ControllerAdapter, GoalWithADurationArrivesOnTime) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(0.0));
  omniwbc_msgs::TrajectoryGoal g;
  g.pose = a.state().desired_pose;
  g.pose.position.z -= 0.1;
  g.duration = 2.0;
  g.law = "quintic";
  ASSERT_EQ(a.trajectory(g), "");
  int cycles = 0;
  for (; cycles < 5000; ++cycles) {  // the robot stands still: only the set point moves
    a.jointStates(r.js);
    a.odometry(r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(cycles * 1e-3));
    if (!a.state().trajectory_active) break;
  }
  EXPECT_NEAR(cycles * 1e-3, 2.0, 2e-3);
  EXPECT_NEAR(a.state().desired_pose.position.z, g.pose.position.z, 1e-9);
  // A duration the path limits (v_max 0.5 m/s) cannot meet: 1 m in 1 s is
  // refused, naming the limit; with ~duration_policy stretch it runs longer.
  g.pose.position.z += 1.0;
  g.duration = 1.0;
  const std::string why = a.trajectory(g);
  EXPECT_NE(why.find("v_max"), std::string::npos) << why;
  ControllerParams stretch;
  stretch.duration_policy = DurationPolicy::Stretch;
  ControllerAdapter b(r.sc, stretch);
  b.jointStates(r.js);
  b.odometry(r.odom);
  ASSERT_TRUE(b.cycle(ros::WallTime::now()));
  b.fillState(ros::Time(0.0));
  g.pose = b.state().desired_pose;
  g.pose.position.z += 1.0;
  ASSERT_EQ(b.trajectory(g), "");
  int stretched = 0;
  for (; stretched < 10000; ++stretched) {
    b.jointStates(r.js);
    b.odometry(r.odom);
    b.cycle(ros::WallTime::now());
    b.fillState(ros::Time(stretched * 1e-3));
    if (!b.state().trajectory_active) break;
  }
  EXPECT_GT(stretched * 1e-3, 15.0 / 8.0 / 0.5 - 0.01);  // the quintic's peak 15/(8T) m/s per m within 0.5 m/s
}

// ~path (nav_msgs/Path): the set point passes through every pose in turn, at
// rest, each at its stamp (counted from the path's header stamp); the legs
// change without allocating; an untimed path takes each leg's shortest time
// within the limits; a bad pose refuses the whole path, naming the pose.
TEST(ControllerAdapter, PathRunsThroughEveryPoseInTurnOnTime) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(0.0));
  const geometry_msgs::Pose start = a.state().desired_pose;
  nav_msgs::Path path;
  path.header.stamp = ros::Time(10.0);
  const double offsets[3][3] = {{0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0.05}};
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = ros::Time(12.0 + 2.0 * i);
    ps.pose = start;
    ps.pose.position.x += offsets[i][0];
    ps.pose.position.y += offsets[i][1];
    ps.pose.position.z += offsets[i][2];
    path.poses.push_back(ps);
  }
  const Eigen::Quaterniond turned = toQuaternion(start.orientation) * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  path.poses[2].pose.orientation = toPose(Vec3::Zero(), turned).orientation;
  ASSERT_EQ(a.path(path), "");
  int reached[3] = {-1, -1, -1};
  std::size_t allocations = 0;
  int cycles = 0;
  for (; cycles < 8000; ++cycles) {
    test::AllocationScope scope;
    a.jointStates(r.js);
    a.odometry(r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(cycles * 1e-3));
    allocations += scope.count();
    const Vec3 d = toVec3(a.state().desired_pose.position);
    for (int i = 0; i < 3; ++i)
      if (reached[i] < 0 && (d - toVec3(path.poses[static_cast<std::size_t>(i)].pose.position)).norm() < 1e-9) {
        reached[i] = cycles + 1;  // cycles run so far
        double speed = 0;
        for (double v : a.state().desired_twist) speed += v * v;
        EXPECT_LT(std::sqrt(speed), 1e-3) << "pose " << i << " is passed at rest";
      }
    if (!a.state().trajectory_active) break;
  }
  EXPECT_EQ(allocations, 0u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(reached[i] * 1e-3, 2.0 * (i + 1), 3e-3) << "pose " << i;
  EXPECT_LT(toQuaternion(a.state().desired_pose.orientation).angularDistance(turned), 1e-9);

  // Untimed: each leg in its shortest time within ~path_*_max (0.5 m/s, 0.5 m/s^2; 0.5 rad/s, 0.5 rad/s^2).
  for (auto& ps : path.poses) ps.header.stamp = ros::Time(0);
  path.poses.resize(1);
  path.poses[0].pose = start;  // back, 0.1 m away along y... from where the last path ended
  ASSERT_EQ(a.path(path), "");
  const double length = (toVec3(start.position) - toVec3(a.state().desired_pose.position)).norm();
  const double angle = toQuaternion(start.orientation).angularDistance(turned);
  // The time-optimal trapezoid (or triangle) of each motion under its (v, a) limits; the slower one times the leg.
  auto fastest = [](double d, double v, double acc) { return d < v * v / acc ? 2 * std::sqrt(d / acc) : d / v + v / acc; };
  const PathLimits lim;
  const double shortest = std::max(fastest(length, lim.v_max, lim.a_max), fastest(angle, lim.w_max, lim.alpha_max));
  int untimed = 0;
  for (; untimed < 10000; ++untimed) {
    a.jointStates(r.js);
    a.odometry(r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(10.0 + untimed * 1e-3));
    if (!a.state().trajectory_active) break;
  }
  EXPECT_NEAR((untimed + 1) * 1e-3, shortest, 2e-3);
  EXPECT_LT((toVec3(a.state().desired_pose.position) - toVec3(start.position)).norm(), 1e-9);

  // Refusals name the pose; nothing starts.
  nav_msgs::Path bad = path;
  bad.poses.clear();
  EXPECT_EQ(a.path(bad), "no poses");
  bad = path;
  bad.header.stamp = ros::Time(5.0);
  bad.poses.push_back(path.poses[0]);
  bad.poses[0].header.stamp = ros::Time(7.0);
  bad.poses[1].header.stamp = ros::Time(6.0);
  EXPECT_NE(a.path(bad).find("pose 1: stamp 6 s is not after the last 7 s"), std::string::npos) << a.path(bad);
  bad.header.stamp = ros::Time(0);  // timed poses without the time they count from
  bad.poses[1].header.stamp = ros::Time(8.0);
  EXPECT_NE(a.path(bad).find("need the path's header stamp"), std::string::npos) << a.path(bad);
  bad.header.stamp = ros::Time(5.0);
  bad.poses[1].header.stamp = ros::Time(7.0);
  bad.poses[1].pose.orientation.w += 0.5;
  EXPECT_NE(a.path(bad).find("pose 1: a non-finite position or an orientation"), std::string::npos) << a.path(bad);
  bad = path;
  bad.poses[0].header.frame_id = "panda_link0";
  EXPECT_NE(a.path(bad).find("pose 0: frame 'panda_link0'"), std::string::npos);
  bad = path;
  bad.poses.assign(ControllerAdapter::kMaxPathPoses + 1, path.poses[0]);
  EXPECT_NE(a.path(bad).find("at most 1000"), std::string::npos);
  bad = path;  // a leg too short for the limits: 1 m in 0.5 s
  bad.header.stamp = ros::Time(1.0);
  bad.poses[0].header.stamp = ros::Time(1.5);
  bad.poses[0].pose.position.x += 1.0;
  EXPECT_NE(a.path(bad).find("v_max"), std::string::npos) << a.path(bad);
  a.cycle(ros::WallTime::now());
  a.fillState(ros::Time(20.0));
  EXPECT_FALSE(a.state().trajectory_active);

  // A planner's path (navfn, global_planner): every pose stamped with the plan's
  // time, the header too: untimed, taken.
  nav_msgs::Path plan = path;
  plan.header.stamp = ros::Time(100.0);
  plan.poses.push_back(path.poses[0]);
  plan.poses[1].pose.position.z += 0.02;
  for (auto& ps : plan.poses) ps.header.stamp = plan.header.stamp;
  ASSERT_EQ(a.path(plan), "");
  // A mode switch leaves the path: the new task frame holds where it is.
  a.jointStates(r.js);
  a.odometry(r.odom);
  a.cycle(ros::WallTime::now());
  ASSERT_EQ(a.setMode(Bodies::Arm), "");
  a.cycle(ros::WallTime::now());
  a.fillState(ros::Time(21.0));
  EXPECT_FALSE(a.state().trajectory_active);
}

// Timed legs that are not whole control periods long: each leg's overshoot
// carries into the next, so the poses arrive on their stamps however many there
// are (dropping it would lose up to a period per leg: 5 ms over these ten).
TEST(ControllerAdapter, PathTimesAddUpOverManyLegs) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(0.0));
  nav_msgs::Path path;
  path.header.stamp = ros::Time(1.0);
  for (int i = 1; i <= 10; ++i) {
    geometry_msgs::PoseStamped ps;
    ps.pose = a.state().desired_pose;
    ps.pose.position.y += 0.005 * i;
    ps.header.stamp = ros::Time(1.0 + 0.2505 * i);
    path.poses.push_back(ps);
  }
  ASSERT_EQ(a.path(path), "");
  int cycles = 0;
  for (; cycles < 5000; ++cycles) {
    a.jointStates(r.js);
    a.odometry(r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(cycles * 1e-3));
    if (!a.state().trajectory_active) break;
  }
  EXPECT_NEAR((cycles + 1) * 1e-3, 2.505, 1.5e-3);
  EXPECT_LT((toVec3(a.state().desired_pose.position) - toVec3(path.poses.back().pose.position)).norm(), 1e-9);
}

// After the contact, through the node's adapter: joint states whose effort
// (the measured torques) holds gravity, then carries a push J^T F at the tool
// that the joint states do not show moving (a hit): the observer detects it,
// ~state names the joint and the scenario's stop reaction brings the path
// clock to rest at its stop_rate; ~clear_collision ends it and the set point
// holds. Declared as expected interaction, the same push is estimated and not
// detected. Allocation-free throughout.
ControllerParams measuredTorque() {
  ControllerParams p;
  p.measured_torque = true;  // joint_states' effort is the measured torque (as sim.launch sets it)
  return p;
}

struct Push {
  Robot r{OMNIWBC_SOURCE_DIR "/scenarios/safety/collision_stop.yaml"};
  std::vector<double> hold, pushed;  // effort: g(q), and g(q) - J^T F (a push the arm resists)
  Push() {
    const Model& m = *r.sc.model;
    Data d(m);
    EXPECT_EQ(gravityTorques(m, d, r.sc.q0), Status::Ok);
    Eigen::VectorXd g = d.gravity;
    EXPECT_EQ(forwardKinematics(m, d, r.sc.q0), Status::Ok);
    Matrix6X J(6, m.nv);
    EXPECT_EQ(frameJacobian(m, d, m.tool_frame, J, Expressed::InS), Status::Ok);
    Vec6 F;
    F << 0, 40, -20, 0, 0, 0;
    const Eigen::VectorXd push = J.transpose() * F;
    for (int j = m.n_base; j < m.nv; ++j) {
      hold.push_back(g[j]);
      pushed.push_back(g[j] - push[j]);
    }
    r.js.effort = hold;
  }
  /// The adapter's first cycle on the held state, then `cycles` cycles with the
  /// push in the effort from cycle `from` on.
  void run(ControllerAdapter& a, int cycles, int from) {
    r.js.effort = hold;
    a.jointStates(r.js);
    a.odometry(r.odom);
    ASSERT_TRUE(a.cycle(ros::WallTime::now()));
    for (int k = 0; k < cycles; ++k) {
      r.js.effort = k >= from ? pushed : hold;
      a.jointStates(r.js);
      a.odometry(r.odom);
      a.cycle(ros::WallTime::now());
    }
  }
};

TEST(ControllerAdapter, AHitIsDetectedNamedAndStoppedThenCleared) {
  Push p;
  ControllerAdapter a(p.r.sc, measuredTorque());
  a.jointStates(p.r.js);
  a.odometry(p.r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(0.0));
  omniwbc_msgs::TrajectoryGoal g;
  g.pose = a.state().desired_pose;
  g.pose.position.y += 0.4;
  g.duration = 2.5;
  g.law = "quintic";
  ASSERT_EQ(a.trajectory(g), "");
  std::size_t allocations = 0;
  int detected = -1, at_rest = -1;
  geometry_msgs::Pose stopped_at;
  for (int k = 0; k < 1500; ++k) {
    test::AllocationScope scope;
    p.r.js.effort = k >= 300 && k < 1200 ? p.pushed : p.hold;
    a.jointStates(p.r.js);
    a.odometry(p.r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(k * 1e-3));
    allocations += scope.count();
    if (k < 300) ASSERT_FALSE(a.state().collision) << "cycle " << k;
    if (a.state().collision && detected < 0) detected = k;
    if (detected >= 0 && at_rest < 0 && a.state().time_rate == 0.0) {
      at_rest = k;
      stopped_at = a.state().desired_pose;
    }
  }
  EXPECT_EQ(allocations, 0u);
  ASSERT_GE(detected, 300);
  EXPECT_LE(detected, 320);  // K_O = 100/s, hold 2 cycles
  EXPECT_EQ(a.state().reaction, "stop");
  EXPECT_EQ(a.state().collision_joint.rfind("panda_joint", 0), 0u) << a.state().collision_joint;
  EXPECT_TRUE(a.state().external_wrench_valid);
  // The clock's rate from 1 to 0 at stop_rate 4/s: 0.25 s.
  ASSERT_GE(at_rest, 0);
  EXPECT_NEAR((at_rest - detected) * 1e-3, 0.25, 0.01);
  EXPECT_EQ(a.state().desired_pose.position.y, stopped_at.position.y);  // and it stays there
  EXPECT_LT(a.state().desired_pose.position.y, g.pose.position.y - 0.1);  // short of the goal
  // While it is latched: no new goal, no mode switch, no new gains (the reaction owns the robot).
  EXPECT_EQ(a.trajectory(g), ControllerAdapter::kCollisionLatched);
  EXPECT_EQ(a.setMode(Bodies::Whole), ControllerAdapter::kCollisionLatched);
  EXPECT_EQ(a.setStiffness(Mat6::Identity() * 1000), ControllerAdapter::kCollisionLatched);
  a.clearCollision();
  a.jointStates(p.r.js);
  a.cycle(ros::WallTime::now());
  a.fillState(ros::Time(2.0));
  EXPECT_FALSE(a.state().collision);
  EXPECT_EQ(a.state().reaction, "");
  EXPECT_FALSE(a.state().trajectory_active);
  EXPECT_NEAR(a.state().desired_pose.position.y, a.state().tool_pose.position.y, 1e-9);  // holds the measured pose
  EXPECT_EQ(a.trajectory(g), "");  // goals are taken again

  // Without ~measured_torque the effort is not read: the observer sees the
  // commanded torques, which match the still joint states: nothing detected.
  {
    ControllerAdapter c(p.r.sc, ControllerParams{});
    ASSERT_NO_FATAL_FAILURE(p.run(c, 300, 100));
    c.fillState(ros::Time(1.0));
    EXPECT_FALSE(c.state().collision);
  }

  // Declared interaction: estimated, not detected.
  ControllerAdapter b(p.r.sc, measuredTorque());
  b.expectedInteraction(true, ros::WallTime::now());
  ASSERT_NO_FATAL_FAILURE(p.run(b, 600, 100));
  b.fillState(ros::Time(1.0));
  EXPECT_FALSE(b.state().collision);
  EXPECT_TRUE(b.state().expected_interaction);
  EXPECT_FALSE(b.expectedInteractionTimedOut());
  EXPECT_GT(std::hypot(b.state().external_wrench[1], b.state().external_wrench[2]), 30.0);

  // A declaration not repeated within ~expected_interaction_timeout (its node died) is dropped: the
  // same push is detected again.
  ControllerParams short_timeout = measuredTorque();
  short_timeout.expected_interaction_timeout = 1.0;
  ControllerAdapter e(p.r.sc, short_timeout);
  e.expectedInteraction(true, ros::WallTime::now() - ros::WallDuration(1.5));
  ASSERT_NO_FATAL_FAILURE(p.run(e, 600, 100));
  e.fillState(ros::Time(1.0));
  EXPECT_FALSE(e.state().expected_interaction);
  EXPECT_TRUE(e.expectedInteractionTimedOut());
  EXPECT_TRUE(e.state().collision);
  e.expectedInteraction(true, ros::WallTime::now());  // a fresh one holds again
  EXPECT_FALSE(e.expectedInteractionTimedOut());
}

// The other two reactions through the adapter: retract moves the set point
// retract_distance along the estimated force from the pose measured at the
// detection (the push J^T F with F = (0, 40, -20) N, estimated as F); reflex
// lowers the stiffness to its floor and follows the force.
TEST(ControllerAdapter, RetractAndReflexTakeTheSetPointAfterAHit) {
  for (const auto kind : {CollisionReactionConfig::Kind::Retract, CollisionReactionConfig::Kind::Reflex}) {
    Push p;
    p.r.sc.reaction.kind = kind;
    ControllerAdapter a(p.r.sc, measuredTorque());
    a.jointStates(p.r.js);
    a.odometry(p.r.odom);
    ASSERT_TRUE(a.cycle(ros::WallTime::now()));
    a.fillState(ros::Time(0.0));
    const Vec3 start = toVec3(a.state().tool_pose.position);
    std::size_t allocations = 0;
    int detected = -1;
    for (int k = 0; k < 1200; ++k) {
      test::AllocationScope scope;
      p.r.js.effort = k >= 100 ? p.pushed : p.hold;
      a.jointStates(p.r.js);
      a.odometry(p.r.odom);
      a.cycle(ros::WallTime::now());
      a.fillState(ros::Time(k * 1e-3));
      allocations += scope.count();
      if (a.state().collision && detected < 0) detected = k;
    }
    EXPECT_EQ(allocations, 0u);
    ASSERT_GE(detected, 100);
    EXPECT_LE(detected, 120);
    EXPECT_EQ(a.state().reaction, toString(kind));
    const Vec3 F(0, 40, -20);
    const Vec3 moved = toVec3(a.state().desired_pose.position) - start;  // the robot stands still: X = start
    if (kind == CollisionReactionConfig::Kind::Retract) {
      const CollisionReactionConfig& c = p.r.sc.reaction;
      EXPECT_LT((moved - c.retract_distance * F.normalized()).norm(), 1e-3) << moved.transpose();
      EXPECT_EQ(a.state().stiffness[0], a.controller().active().config().impedance.K(0, 0));
    } else {
      EXPECT_GT(moved.dot(F.normalized()), 0.01) << moved.transpose();  // yields along the force
      EXPECT_LT(moved.cross(F.normalized()).norm(), 0.2 * moved.norm());
      EXPECT_NEAR(a.state().stiffness[0], p.r.sc.reaction.stiffness_floor * p.r.sc.controller.impedance.K(0, 0), 1e-9);
    }
    a.clearCollision();
    a.jointStates(p.r.js);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(2.0));
    EXPECT_EQ(a.state().reaction, "");
    EXPECT_NEAR(a.state().stiffness[0], p.r.sc.controller.impedance.K(0, 0), 1e-9);  // restored
  }
}

// A chassis contact through the adapter (scenarios/collision/chassis_hits_leg.yaml,
// whole-body mode, the base detector on, the stop backing off 0.1 m): the
// controller drives the base towards a goal 1.5 m along x while the odometry
// shows it standing (held by something in the way); the base detector names
// the chassis, the stop brakes and the base command turns back, away from the
// contact, at the back-off speed, and gives up when the base does not move.
// Allocation-free.
TEST(ControllerAdapter, AChassisContactBrakesAndBacksTheBaseOff) {
  Push p;
  p.r = Robot(OMNIWBC_SOURCE_DIR "/scenarios/collision/chassis_hits_leg.yaml");
  Scenario& sc = p.r.sc;
  sc.reaction.base_back_off = 0.1;
  sc.reaction.base_back_off_speed = 0.1;
  const Model& m = *sc.model;
  Data d(m);
  ASSERT_EQ(gravityTorques(m, d, sc.q0), Status::Ok);
  p.r.js.effort.clear();
  for (int j = m.n_base; j < m.nv; ++j) p.r.js.effort.push_back(d.gravity[j]);  // the arm holds: no arm residual
  ControllerAdapter a(sc, measuredTorque());
  a.jointStates(p.r.js);
  a.odometry(p.r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(0.0));
  geometry_msgs::PoseStamped goal;
  goal.pose = a.state().desired_pose;
  goal.pose.position.x += 1.5;
  ASSERT_EQ(a.equilibrium(goal), "");
  std::size_t allocations = 0;
  int detected = -1;
  double forward = 0, back = 0, fastest_back = 0;
  for (int k = 0; k < 6000; ++k) {
    test::AllocationScope scope;
    a.jointStates(p.r.js);
    a.odometry(p.r.odom);
    a.cycle(ros::WallTime::now());
    a.fillState(ros::Time(k * 1e-3));
    allocations += scope.count();
    const double vx = a.cmdVel().linear.x, v = std::hypot(a.cmdVel().linear.x, a.cmdVel().linear.y);
    if (detected < 0) forward = std::max(forward, vx);
    if (a.state().collision && detected < 0) detected = k;
    if (detected >= 0 && k > detected + 500) {
      back = std::min(back, vx);
      fastest_back = std::max(fastest_back, v);
    }
  }
  EXPECT_EQ(allocations, 0u);
  ASSERT_GE(detected, 0) << "the base detector did not fire";
  EXPECT_EQ(a.state().collision_joint, m.joint_names[Model::kChassisBody]);
  EXPECT_EQ(a.state().reaction, "stop");
  EXPECT_GT(forward, 0.01);                // it was driving forward
  EXPECT_LT(back, -0.05);                  // then backs off, away from the blocked front
  EXPECT_LE(fastest_back, 0.1 + 1e-9);     // at the back-off speed at most
  // The base never moves (held): the back-off gives up after d / v + v / a + 1 s and the brake holds.
  EXPECT_LT(std::hypot(a.cmdVel().linear.x, a.cmdVel().linear.y), 1e-9);
}

// ros/spencer_tracking_msgs re-creates SPENCER's two tracker messages: the
// MD5 sums (over the field types and names) must be the ones SPENCER's own
// generated code carries, or the tracker's topic would not connect
// (28bdd0d6..., 21c0b1a5...: as in the rosserial/roslisp/JavaScript code
// generated from spencer_people_tracking's messages in public repositories).
TEST(SpencerMessages, HaveTheMd5SumsOfSpencersOwn) {
  EXPECT_STREQ(ros::message_traits::MD5Sum<spencer_tracking_msgs::TrackedPerson>::value(),
               "28bdd0d6d6551c668e4fde8aecdf1885");
  EXPECT_STREQ(ros::message_traits::MD5Sum<spencer_tracking_msgs::TrackedPersons>::value(),
               "21c0b1a57c4933e68f39aa3802861828");
  EXPECT_STREQ(ros::message_traits::DataType<spencer_tracking_msgs::TrackedPersons>::value(),
               "spencer_tracking_msgs/TrackedPersons");
}

// The hand-off to the publish thread: the writer never sees a partly read
// buffer and the reader never a partly written one (each message's entries
// all equal its number), the numbers arrive in order, the last one always
// arrives, and every message not published is counted as overwritten.
TEST(PublishThread, LatestMessageIsNeverTornAndTheLastOneArrives) {
  PublishThread thread;
  std_msgs::Float64MultiArray proto;
  proto.data.assign(7, -1.0);
  std::atomic<long> received{0}, torn{0}, out_of_order{0};
  double last = -1.0;
  LatestMessage<std_msgs::Float64MultiArray>& slot =
      thread.add(proto, std::function<void(const std_msgs::Float64MultiArray&)>(
                            [&](const std_msgs::Float64MultiArray& m) {
                              for (double v : m.data)
                                if (v != m.data[0]) ++torn;
                              if (m.data[0] <= last) ++out_of_order;
                              last = m.data[0];
                              ++received;
                            }));
  thread.start();
  const int n = 200000;
  std::size_t allocations = 0;
  for (int k = 0; k < n; ++k) {
    test::AllocationScope scope;
    std_msgs::Float64MultiArray& m = slot.back();
    for (double& v : m.data) v = k;
    slot.commit();
    thread.notify();
    allocations += scope.count();
    if (k % 1000 == 0) std::this_thread::yield();
  }
  thread.stop();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(out_of_order.load(), 0);
  EXPECT_EQ(last, n - 1.0);
  EXPECT_GT(received.load(), 0);
  EXPECT_EQ(static_cast<unsigned long>(received.load()) + slot.overwritten(), static_cast<unsigned long>(n));
}

// The node's 1 kHz path as it runs: cycle, the commands and ~state handed to
// ControllerOutputs (the node's own class), with a path running to the end and
// the watchdog's safe output on the way: the control thread allocates nothing,
// and what the sinks (the node's publishers) last received is the last cycle's.
TEST(ControllerOutputs, TheCycleAndItsHandOffAllocateNothingAndTheLastCommandIsPublished) {
  Robot r;
  ControllerAdapter a(r.sc, ControllerParams{});
  std::mutex mu;
  std_msgs::Float64MultiArray last_effort;
  geometry_msgs::Twist last_cmd_vel;
  omniwbc_msgs::ControllerState last_state;
  long efforts = 0, states = 0, tfs = 0, tf_not_increasing = 0, non_finite = 0;
  ros::Time last_tf;
  OutputSinks sinks;
  sinks.effort = [&](const std_msgs::Float64MultiArray& m) {
    std::lock_guard<std::mutex> l(mu);
    if (!finite(m)) ++non_finite;
    last_effort = m;
    ++efforts;
  };
  sinks.cmd_vel = [&](const geometry_msgs::Twist& m) {
    std::lock_guard<std::mutex> l(mu);
    last_cmd_vel = m;
  };
  sinks.wheel_speeds = [&](const std_msgs::Float64MultiArray& m) {
    std::lock_guard<std::mutex> l(mu);
    if (!finite(m)) ++non_finite;
  };
  sinks.state = [&](const omniwbc_msgs::ControllerState& m) {
    std::lock_guard<std::mutex> l(mu);
    last_state = m;
    ++states;
  };
  sinks.desired_tf = [&](const geometry_msgs::TransformStamped& t) {
    std::lock_guard<std::mutex> l(mu);
    if (t.header.stamp <= last_tf) ++tf_not_increasing;
    last_tf = t.header.stamp;
    ++tfs;
  };
  ControllerOutputs out(a, sinks);
  out.start();
  a.jointStates(r.js);
  a.odometry(r.odom);
  ASSERT_TRUE(a.cycle(ros::WallTime::now()));
  a.fillState(ros::Time(1.0));
  geometry_msgs::PoseStamped goal;
  goal.pose = a.state().tool_pose;
  goal.pose.position.y += 1.0;  // 3 s at 0.5 m/s and 0.5 m/s^2: the set point moves until the last cycle
  ASSERT_EQ(a.equilibrium(goal), "");
  std::size_t allocations = 0;
  bool saw_safe = false;
  for (int k = 0; k < 3000; ++k) {
    test::AllocationScope scope;
    if (k < 1000 || k >= 1100) {  // stale in between: the watchdog's safe output
      a.jointStates(r.js);
      a.odometry(r.odom);
    }
    a.cycle(ros::WallTime::now() + ros::WallDuration(k >= 1000 && k < 1100 ? 1.0 : 0.0));
    saw_safe = saw_safe || a.controller().output().safe_output;
    out.commands(a);
    if (a.stateDue()) {
      a.fillState(ros::Time(2.0 + k * 1e-3));
      out.state(a);
    }
    allocations += scope.count();
    if (k % 10 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let the publisher run
  }
  out.stop();  // publishes what is left
  EXPECT_EQ(allocations, 0u);
  std::lock_guard<std::mutex> l(mu);
  EXPECT_EQ(non_finite, 0);
  EXPECT_GT(efforts, 10);
  EXPECT_GT(states, 10);
  EXPECT_EQ(tf_not_increasing, 0);
  EXPECT_GT(tfs, 10);
  EXPECT_TRUE(a.state().trajectory_active);  // the commands changed up to the last cycle
  EXPECT_EQ(last_effort.data, a.effort().data);  // so this is the last cycle's, not an earlier one's
  EXPECT_EQ(last_cmd_vel.linear.y, a.cmdVel().linear.y);
  EXPECT_EQ(last_state.cycles, a.state().cycles);
  EXPECT_TRUE(saw_safe);
  EXPECT_FALSE(last_state.safe_output);
}

}  // namespace
}  // namespace omniwbc::ros_adapter
