#pragma once
// The controller node's logic without its ROS plumbing (docs/ros.md): messages
// in, omniwbc::ModeSwitchingController, messages out. Built once (allocates,
// may throw); after start-up the inputs and cycle() do not allocate (tested with
// the allocation counter, ros/omniwbc_ros/test/test_controller_adapter.cpp),
// publishing is the node's.
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Path.h>
#include <omniwbc_msgs/ControllerState.h>
#include <omniwbc_msgs/TrajectoryGoal.h>
#include <ros/time.h>
#include <std_msgs/Float64MultiArray.h>

#include "omniwbc/control/collision_reaction.hpp"
#include "omniwbc/control/mode_switch.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "ros_conversions.hpp"

namespace omniwbc::ros_adapter {

struct ControllerParams {
  double rate = 1000.0;              ///< Hz
  double state_timeout = 0.05;       ///< s: older joint states or odometry -> safe output
  double scaling_timeout = 0.0;      ///< s: an older speed scaling stops the path (0: no check)
  double wrench_timeout = 0.1;       ///< s: an older external wrench is not used
  /// s: a ~expected_interaction true not repeated for this long is dropped and
  /// detection resumes (a guiding node that died must not leave it off); 0: it
  /// holds until a false.
  double expected_interaction_timeout = 1.0;
  double blend_time = 0.5;           ///< s of a mode switch
  int state_every = 10;              ///< ~state every this many cycles
  std::string world_frame = "odom";
  PathLimits limits;                 ///< of ~equilibrium_pose paths
  /// A ~trajectory goal whose duration the limits cannot meet: refused with the
  /// shortest duration that would do (as scenario files), or stretched to it.
  DurationPolicy duration_policy = DurationPolicy::Refuse;
  double translational_stiffness = -1, rotational_stiffness = -1;  ///< < 0: the scenario's
  /// ~measured_torque: joint_states' effort is the joint torques the robot
  /// measures (link side, gravity included: franka's tau_J, the sim node's),
  /// for the observer; false (the default): the observer takes the commanded torques.
  bool measured_torque = false;
  /// Send tau - g(q) on ~arm_effort_command: for an arm whose own controller
  /// already compensates gravity (franka_hw does), so that it is not counted twice.
  bool subtract_gravity = false;
};

/// Live gains (dynamic_reconfigure, franka's names); a value <= 0 (kn < 0) keeps the scenario's.
struct LiveGains {
  double translational_stiffness = 0, rotational_stiffness = 0, nullspace_stiffness = -1, damping_ratio = 0;
};

const char* modeName(Bodies b) noexcept;
/// A pose's frame within a path's: empty (the path's), or the same, an empty
/// path frame meaning `world` (S).
bool sameFrame(const std::string& pose_frame, const std::string& path_frame, const std::string& world);

class ControllerAdapter {
 public:
  /// Throws omniwbc::Error naming the parameter that does not fit.
  ControllerAdapter(const Scenario& scenario, const ControllerParams& params);

  // Inputs; a refused message returns why (empty: taken).
  void jointStates(const sensor_msgs::JointState& js) {
    if (robot_.jointStates(js)) input_stamp_ = js.header.stamp;
  }
  void odometry(const nav_msgs::Odometry& o) { (void)robot_.odometry(o); }
  std::string equilibrium(const geometry_msgs::PoseStamped& p);
  std::string trajectory(const omniwbc_msgs::TrajectoryGoal& g);
  /// ~path: the poses in turn, each leg a PoseTrajectory (trapezoid) from rest
  /// to rest. Stamps all equal, zero or the header's (a planner's plan time): each leg in
  /// the shortest time ~path_*_max allow; otherwise pose i is reached its stamp
  /// minus the path's header stamp after the path starts, on the controller's
  /// path clock (strictly increasing; ~duration_policy applies to each leg).
  /// At most kMaxPathPoses poses; the whole path is refused if one pose is, naming it.
  std::string path(const nav_msgs::Path& p);
  static constexpr std::size_t kMaxPathPoses = 1000;
  /// Why a goal, a gain or a mode is refused while a collision is latched.
  static const char* const kCollisionLatched;
  void speedScaling(double s, ros::WallTime now) noexcept;
  void speedLimit(double s) noexcept;
  std::string externalWrench(const geometry_msgs::WrenchStamped& w, ros::WallTime now);
  std::string setStiffness(const Mat6& K);
  std::string setGains(const LiveGains& g);
  std::string setMode(Bodies mode);
  /// ~expected_interaction: while true no collision is detected (a person
  /// guiding the robot, a planned push); the estimate still runs.
  /// A true holds for params().expected_interaction_timeout after `now`.
  void expectedInteraction(bool expected, ros::WallTime now) noexcept;
  /// The last true timed out (no message since): until the next message.
  bool expectedInteractionTimedOut() const noexcept { return expected_timed_out_; }
  /// ~clear_collision: forgets the detection and ends its reaction (the
  /// stiffness and the base brake restored); the set point holds where it is.
  void clearCollision() noexcept;

  /// One control cycle at wall time `now`: the law, or the safe output when an
  /// input is stale. false before the robot's first complete state (no command).
  bool cycle(ros::WallTime now) noexcept;
  /// Fills state() (stamp: `stamp`); due every state_every cycles.
  bool stateDue() const noexcept { return cycles_ % params_.state_every == 0; }
  void fillState(ros::Time stamp) noexcept;

  const std_msgs::Float64MultiArray& effort() const noexcept { return effort_; }
  const geometry_msgs::Twist& cmdVel() const noexcept { return cmd_vel_; }
  const std_msgs::Float64MultiArray& wheelSpeeds() const noexcept { return wheels_; }
  const omniwbc_msgs::ControllerState& state() const noexcept { return state_; }
  /// ^S T_D, for the TF of frame D.
  geometry_msgs::Transform desiredTransform() const { return toTransform(desired_.p, desired_.q); }
  const ModeSwitchingController& controller() const noexcept { return ctl_; }
  const ControllerParams& params() const noexcept { return params_; }
  bool started() const noexcept { return started_; }
  /// Control periods in which no cycle ran (the node fell behind by them).
  void countMissedCycles(unsigned long n) noexcept { missed_ += n; }
  /// The wall time the node measured for the last cycle (reported on ~state).
  void setCycleTime(double seconds) noexcept { cycle_time_ = seconds; }

 private:
  /// The legs in turn from the set point in force; each spec's p0/q0 is set here.
  std::string startLegs(std::vector<PoseTrajectorySpec> specs);
  bool pathActive() const noexcept { return leg_ < legs_.size(); }
  std::string unavailable(Bodies mode) const;
  void holdCurrentPose() noexcept;
  void advanceSetPoint(double dt, ros::WallTime now) noexcept;
  /// The safety unit's scaling, or 0 when ~speed_scaling_timeout requires one and none is fresh.
  double requiredScaling(ros::WallTime now) const noexcept;
  void fillCommands() noexcept;
  /// The scenario's reaction (controller.observer.detection.reaction) at the
  /// cycle of the detection, as the library's Simulator runs it.
  void react() noexcept;

  ModelPtr model_;
  ControllerConfig base_cfg_;
  ControllerParams params_;
  ModeSwitchingController ctl_;
  RobotStateInput robot_;
  Data fk_;
  bool started_ = false;
  double scaling_ = 1.0, limit_ = 1.0;
  ros::WallTime last_scaling_;
  bool have_scaling_ = false;
  Vec6 wrench_ = Vec6::Zero();
  ros::WallTime last_wrench_;
  bool have_wrench_ = false;
  unsigned long cycles_ = 0, missed_ = 0;
  ros::Time input_stamp_;
  double cycle_time_ = 0;
  DesiredPose desired_;
  Vec6 nominal_twist_ = Vec6::Zero();
  Eigen::Vector3d nominal_base_rate_ = Eigen::Vector3d::Zero();
  Data gravity_;  // g(q) for subtract_gravity
  std::vector<PoseTrajectory> legs_;  // the path being run: legs_[leg_] now
  std::size_t leg_ = 0;
  TimeScaling clock_;
  CollisionReaction reaction_;
  bool collision_seen_ = false;  // a detection this node reacted to (until clearCollision)
  bool reaction_stop_ = false;   // the stop reaction: the path clock goes to rest
  bool expected_ = false;
  bool expected_timed_out_ = false;
  ros::WallTime expected_stamp_;
  Mat6 K_before_reaction_ = Mat6::Zero();  // the reflex lowers K; clearCollision restores it
  bool stiffness_lowered_ = false;
  std_msgs::Float64MultiArray effort_, wheels_;
  geometry_msgs::Twist cmd_vel_;
  omniwbc_msgs::ControllerState state_;
};

}  // namespace omniwbc::ros_adapter
