// The controller node's cycle without a ROS master (ControllerAdapter): after
// start-up the inputs and the cycle allocate nothing, with a path running, a
// mode switch blending and the watchdog's safe output; the commands are never
// NaN; stale and bad inputs give the documented safe output, named.
#include <gtest/gtest.h>

#include <cmath>

#include "controller_adapter.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc::ros_adapter {
namespace {

struct Robot {
  Scenario sc = loadScenarios(OMNIWBC_SOURCE_DIR "/scenarios/thesis/whole_body.yaml").front();
  sensor_msgs::JointState js;
  nav_msgs::Odometry odom;
  Robot() {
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

}  // namespace
}  // namespace omniwbc::ros_adapter
