// omniwbc_controller: the whole-body impedance controller as a ROS 1 node
// (docs/ros.md). A thin adapter: the control law is omniwbc::Controller
// (middleware-free, allocation-free update()); this file maps topics to its
// inputs and outputs, the way franka_ros' Cartesian impedance example and
// Robotnik's base interface name them.
//
// in:  /joint_states (sensor_msgs/JointState, arm joints by name),
//      odom (nav_msgs/Odometry: x, y, yaw and the base twist in V),
//      ~equilibrium_pose (geometry_msgs/PoseStamped in S, reached along the
//      library's trajectory under its path limits), ~speed_scaling (std_msgs/Float64)
// out: ~arm_effort_command (std_msgs/Float64MultiArray, ros_control's
//      JointGroupEffortController convention), ~cmd_vel (geometry_msgs/Twist in V),
//      ~wheel_speeds (std_msgs/Float64MultiArray), ~state (omniwbc_msgs/ControllerState),
//      TF of the desired frame D
// srv: ~set_stiffness (omniwbc_msgs/SetStiffness, the full 6 x 6 K)
// Watchdog: joint states or odometry older than ~state_timeout -> the
// controller's documented safe output (zero base twist, gravity hold), named
// in ~state.fault.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <omniwbc_msgs/ControllerState.h>
#include <omniwbc_msgs/SetStiffness.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omniwbc/control/controller.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "ros_conversions.hpp"

namespace omniwbc::ros_adapter {
namespace {

const char* modeName(Bodies b) { return b == Bodies::Base ? "base" : b == Bodies::Arm ? "arm" : "whole"; }

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
    Scenario sc = loadScenarioParam(pnh_);
    model_ = sc.model;
    robot_.emplace(*model_, "omniwbc_controller");
    const Model& m = *model_;
    ControllerConfig cfg = sc.controller;
    double kt = -1, kr = -1;
    pnh_.param("translational_stiffness", kt, -1.0);  // franka_ros' names; < 0: the scenario's
    pnh_.param("rotational_stiffness", kr, -1.0);
    if (kt >= 0) cfg.impedance.K.topLeftCorner<3, 3>() = kt * Mat3::Identity();
    if (kr >= 0) cfg.impedance.K.bottomRightCorner<3, 3>() = kr * Mat3::Identity();
    double rate = 1000.0;
    pnh_.param("rate", rate, 1000.0);
    cfg.dt = 1.0 / rate;
    ctl_ = std::make_unique<Controller>(model_, cfg);
    pnh_.param("state_timeout", timeout_, 0.05);
    pnh_.param("state_every", state_every_, 10);
    if (!(timeout_ > 0) || state_every_ < 1 || !(rate > 0))
      throw Error("omniwbc_controller", "~state_timeout and ~rate must be positive, ~state_every at least 1");
    pnh_.param<std::string>("world_frame", world_frame_, "odom");
    double v = 0.5, a = 0.5, w = 0.5, al = 0.5;
    pnh_.param("path_v_max", v, 0.5);
    pnh_.param("path_a_max", a, 0.5);
    pnh_.param("path_w_max", w, 0.5);
    pnh_.param("path_alpha_max", al, 0.5);
    limits_ = PathLimits{v, a, w, al};
    if (!(v > 0 && a > 0 && w > 0 && al > 0)) throw Error("omniwbc_controller", "~path_*_max must be positive");
    effort_.data.assign(static_cast<std::size_t>(m.armDofs()), 0.0);
    wheels_.data.assign(m.wheels.size(), 0.0);
    state_.tau.assign(static_cast<std::size_t>(m.armDofs()), 0.0);

    js_sub_ = nh_.subscribe("joint_states", 10, &ControllerNode::jointStates, this, ros::TransportHints().tcpNoDelay());
    odom_sub_ = nh_.subscribe("odom", 10, &ControllerNode::odometry, this, ros::TransportHints().tcpNoDelay());
    goal_sub_ = pnh_.subscribe("equilibrium_pose", 1, &ControllerNode::equilibrium, this);
    scale_sub_ = pnh_.subscribe("speed_scaling", 1, &ControllerNode::speedScaling, this);
    effort_pub_ = pnh_.advertise<std_msgs::Float64MultiArray>("arm_effort_command", 1);
    cmd_vel_pub_ = pnh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    wheel_pub_ = pnh_.advertise<std_msgs::Float64MultiArray>("wheel_speeds", 1);
    state_pub_ = pnh_.advertise<omniwbc_msgs::ControllerState>("state", 10);
    stiffness_srv_ = pnh_.advertiseService("set_stiffness", &ControllerNode::setStiffness, this);
    timer_ = nh_.createSteadyTimer(ros::WallDuration(cfg.dt), &ControllerNode::cycle, this);
    ROS_INFO("omniwbc_controller: %s, mode %s, %.0f Hz, state timeout %.3f s", m.name.c_str(), modeName(cfg.mode), rate,
             timeout_);
  }

 private:
  // Dropped messages are not stamped: the watchdog sees the input stale.
  void jointStates(const sensor_msgs::JointState& js) { (void)robot_->jointStates(js); }
  void odometry(const nav_msgs::Odometry& o) { (void)robot_->odometry(o); }

  void equilibrium(const geometry_msgs::PoseStamped& p) {
    if (!p.header.frame_id.empty() && p.header.frame_id != world_frame_)
      ROS_WARN("omniwbc_controller: equilibrium_pose in '%s', taken as '%s'", p.header.frame_id.c_str(),
               world_frame_.c_str());
    const Vec3 pos = toVec3(p.pose.position);
    const geometry_msgs::Quaternion& o = p.pose.orientation;
    const double n = std::sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z);
    if (!pos.allFinite() || !std::isfinite(n) || std::abs(n - 1.0) > 1e-3) {
      ROS_ERROR("omniwbc_controller: equilibrium_pose refused: a non-finite position or an orientation that is not "
                "a unit quaternion (norm %g)", n);
      return;
    }
    if (!started_) {
      ROS_WARN("omniwbc_controller: equilibrium_pose before the first state: ignored");
      return;
    }
    // From where the set point is now to the new pose, under the path limits.
    PoseTrajectorySpec spec;
    spec.p0 = desired_.p;
    spec.q0 = desired_.q;
    spec.p1 = pos;
    spec.q1 = toQuaternion(p.pose.orientation);
    spec.limits = limits_;
    try {
      path_.emplace(spec);
    } catch (const Error& e) {
      ROS_ERROR("omniwbc_controller: equilibrium_pose refused: %s", e.what());
      return;
    }
    clock_.reset(0.0, std::min(1.0, scaling_));  // a person near: the new path starts slowed down too
  }

  void speedScaling(const std_msgs::Float64& s) {
    scaling_ = std::isfinite(s.data) ? std::clamp(s.data, 0.0, 1.0) : 0.0;  // NaN: stop
  }

  bool setStiffness(omniwbc_msgs::SetStiffness::Request& req, omniwbc_msgs::SetStiffness::Response& res) {
    Mat6 K;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) K(r, c) = req.stiffness[static_cast<std::size_t>(6 * r + c)];
    const Status s = ctl_->setStiffness(K);
    res.success = s == Status::Ok;
    res.message = s == Status::Ok ? "ok" : std::string("refused: ") + toString(s) + " (K must be finite, symmetric, SPD)";
    return true;
  }

  /// The set point this cycle: held, or along the path on the relaxed clock.
  void advanceSetPoint(double dt) {
    nominal_twist_.setZero();
    if (!path_) return;
    clock_.step(dt, scaling_);
    desired_ = path_->at(clock_.apply(*path_));
    const DesiredPose nominal = path_->at(path_->law(clock_.tau()));  // at rate 1: what the safety unit scales
    nominal_twist_ << nominal.v, nominal.w;
    if (clock_.tau() >= path_->duration()) {
      desired_.v.setZero();
      desired_.w.setZero();
      desired_.a.setZero();
      desired_.alpha.setZero();
      path_.reset();
    }
  }

  void start() {
    // Hold the pose the tool has at the first state.
    Data d(*model_);
    if (forwardKinematics(*model_, d, robot_->q()) != Status::Ok) return;
    const SE3& X = d.oMf[static_cast<std::size_t>(ctl_->config().frame)];
    desired_ = DesiredPose{};
    desired_.p = X.p;
    desired_.q = Eigen::Quaterniond(X.R);
    ctl_->reset(robot_->q(), robot_->qd());
    started_ = true;
  }

  void cycle(const ros::SteadyTimerEvent&) {
    if (!robot_->complete()) return;  // before the robot's first state
    if (!started_) start();
    const ros::WallTime now = ros::WallTime::now();
    const double dt = ctl_->config().dt;
    if ((now - robot_->lastJointStates()).toSec() > timeout_)
      ctl_->holdSafe("stale joint states");
    else if ((now - robot_->lastOdometry()).toSec() > timeout_)
      ctl_->holdSafe("stale odometry");
    else {
      advanceSetPoint(dt);
      (void)ctl_->update(robot_->q(), robot_->qd(), desired_);  // not Ok: the safe output, reported on ~state
    }
    publish();
  }

  void publish() {
    const Model& m = *model_;
    const ControllerOutput& out = ctl_->output();
    for (int j = 0; j < m.armDofs(); ++j) effort_.data[static_cast<std::size_t>(j)] = out.tau[m.n_base + j];
    effort_pub_.publish(effort_);
    geometry_msgs::Twist tw;
    tw.linear.x = out.base_twist[0];
    tw.linear.y = out.base_twist[1];
    tw.angular.z = out.base_twist[2];
    cmd_vel_pub_.publish(tw);
    for (std::size_t w = 0; w < wheels_.data.size(); ++w) wheels_.data[w] = out.wheel_speeds[static_cast<Eigen::Index>(w)];
    wheel_pub_.publish(wheels_);
    if (++count_ % state_every_ != 0) return;
    const ros::Time stamp = ros::Time::now();
    state_.header.stamp = stamp;
    state_.header.frame_id = world_frame_;
    state_.mode = modeName(ctl_->config().mode);
    const Data& d = ctl_->data();
    state_.tool_pose = toPose(d.oMf[static_cast<std::size_t>(ctl_->config().frame)]);
    state_.desired_pose = toPose(desired_.p, desired_.q);
    for (int i = 0; i < 6; ++i) {
      state_.desired_twist[static_cast<std::size_t>(i)] = nominal_twist_[i];
      state_.pose_error[static_cast<std::size_t>(i)] = out.error.x[i];
      state_.pose_error_rate[static_cast<std::size_t>(i)] = out.error.xd[i];
    }
    for (int j = 0; j < m.armDofs(); ++j) state_.tau[static_cast<std::size_t>(j)] = out.tau[m.n_base + j];
    for (int i = 0; i < 3; ++i) state_.base_velocity[static_cast<std::size_t>(i)] = out.base_twist[i];
    const Mat6& K = ctl_->config().impedance.K;
    const Mat6& D = ctl_->damping();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        state_.stiffness[static_cast<std::size_t>(6 * r + c)] = K(r, c);
        state_.damping[static_cast<std::size_t>(6 * r + c)] = D(r, c);
      }
    state_.limits = out.limits;
    state_.safe_output = out.safe_output;
    state_.status = toString(out.status);
    state_.fault = out.fault;
    state_.speed_scaling = scaling_;
    state_pub_.publish(state_);
    geometry_msgs::TransformStamped t;
    t.header = state_.header;
    t.child_frame_id = "omniwbc_desired";
    t.transform = toTransform(desired_.p, desired_.q);
    tf_.sendTransform(t);
  }

  ros::NodeHandle nh_, pnh_;
  ModelPtr model_;
  std::unique_ptr<Controller> ctl_;
  std::optional<RobotStateInput> robot_;
  bool started_ = false;
  double timeout_ = 0.05, scaling_ = 1.0;
  int state_every_ = 10;
  long count_ = 0;
  std::string world_frame_;
  DesiredPose desired_;
  Vec6 nominal_twist_ = Vec6::Zero();
  PathLimits limits_;
  std::optional<PoseTrajectory> path_;
  TimeScaling clock_;
  std_msgs::Float64MultiArray effort_, wheels_;
  omniwbc_msgs::ControllerState state_;
  ros::Subscriber js_sub_, odom_sub_, goal_sub_, scale_sub_;
  ros::Publisher effort_pub_, cmd_vel_pub_, wheel_pub_, state_pub_;
  ros::ServiceServer stiffness_srv_;
  ros::SteadyTimer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  ros::init(argc, argv, "omniwbc_controller");
  try {
    omniwbc::ros_adapter::ControllerNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const omniwbc::Error& e) {
    ROS_FATAL("omniwbc_controller: %s", e.what());
    return 2;
  }
  return 0;
}
