// omniwbc_sim: a simulated RB-KAIROS+ in real time (docs/ros.md), on the
// library's Engine: the built-in plant (~engine builtin, the default) or
// MuJoCo with mecanum rollers (~engine mujoco, as `omniwbc sim --engine
// mujoco`, with the scenario's mujoco section). It publishes what the real
// robot with a torque-controlled arm publishes and takes the same commands:
// out: joint_states (the arm joints: position, velocity, applied torque), odom
//      (nav_msgs/Odometry: the base pose in S, its twist in V; from the
//      engine's sensed state, i.e. MuJoCo's wheel odometry with
//      mujoco.base_pose: odometry), /tf (odom -> chassis), /clock
//      (use_sim_time), ~tool_pose (geometry_msgs/PoseStamped: the true tool
//      pose, the model's kinematics of the true q: for tests), with MuJoCo
//      ~mujoco_tool_pose (the tool's site in MuJoCo's world)
// in:  arm_effort_command (std_msgs/Float64MultiArray), cmd_vel (geometry_msgs/Twist in V)
// srv: ~apply_wrench (omniwbc_msgs/ApplyWrench: a push), ~publish_odometry
//      (std_srvs/SetBool: stop or restart the odometry, to test a watchdog)
// The base follows cmd_vel as each engine takes it (the Plant's velocity loop
// on the rates in S; MuJoCo's wheel servos on the wheel speeds of eq. 2.30)
// and stops when no command came for the scenario's plant.base_command_timeout
// (the base controller's own watchdog, the engine's: slowed to rest at
// plant.base_stop_deceleration). An engine fault (divergence, a MuJoCo error or bad-state
// warning) is logged with ROS_ERROR and stops the robot's outputs (the
// controller's watchdog then holds the arm); /clock runs on. ~lockstep: each
// step waits for a command sent after the last state (with the controller's
// ~trigger joint_states, one control cycle per plant step, whatever the load).
#include <cmath>
#include <limits>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <omniwbc_msgs/ApplyWrench.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "ros_conversions.hpp"
#include "sim_engine.hpp"

namespace omniwbc::ros_adapter {
namespace {

bool allFinite(const std::vector<double>& v) {
  for (const double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
    const Scenario sc = loadScenarioParam(pnh_);
    model_ = sc.model;
    const Model& m = *model_;
    std::string kind;
    pnh_.param<std::string>("engine", kind, "builtin");
    sim_ = std::make_unique<SimEngine>(kind, sc);
    dt_ = sc.plant.dt;
    if (const Status s = sim_->engine().reset(sc.q0, sc.qd0); s != Status::Ok)
      throw Error(sc.source, std::string("the ") + sim_->engine().name() + " engine refused the start state (" +
                                 toString(s) + ") " + sim_->engine().faultMessage());
    data_ = std::make_unique<Data>(m);
    tau_ = Eigen::VectorXd::Zero(m.nv);
    tau_ext_ = Eigen::VectorXd::Zero(m.nv);
    wheel_speeds_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.wheels.size()));
    pnh_.param("command_timeout", command_timeout_, 0.1);
    pnh_.param("odometry_every", odom_every_, 1);
    pnh_.param("tf_every", tf_every_, 10);
    pnh_.param("lockstep", lockstep_, false);
    if (odom_every_ < 1 || tf_every_ < 1 || !(command_timeout_ > 0))
      throw Error("omniwbc_sim", "~odometry_every and ~tf_every must be at least 1, ~command_timeout positive");
    js_.name.assign(m.joint_names.begin() + m.n_base, m.joint_names.end());
    js_.position.assign(js_.name.size(), 0.0);
    js_.velocity.assign(js_.name.size(), 0.0);
    js_.effort.assign(js_.name.size(), 0.0);
    odom_.header.frame_id = "odom";
    odom_.child_frame_id = m.body_names[Model::kChassisBody];
    js_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    tool_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("tool_pose", 10);
    if (sim_->isMujoco()) engine_tool_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("mujoco_tool_pose", 10);
    effort_sub_ = nh_.subscribe("arm_effort_command", 1, &SimNode::effort, this, ros::TransportHints().tcpNoDelay());
    cmd_vel_sub_ = nh_.subscribe("cmd_vel", 1, &SimNode::cmdVel, this, ros::TransportHints().tcpNoDelay());
    wrench_srv_ = pnh_.advertiseService("apply_wrench", &SimNode::applyWrench, this);
    odom_srv_ = pnh_.advertiseService("publish_odometry", &SimNode::publishOdometry, this);
    checkWarnings();
    publish();
    timer_ = nh_.createSteadyTimer(ros::WallDuration(dt_), &SimNode::step, this);
    ROS_INFO("omniwbc_sim: %s from %s on the %s engine, dt %.4f s, in real time", m.name.c_str(), sc.source.c_str(),
             sim_->engine().name(), dt_);
  }

 private:
  double time() const { return static_cast<double>(steps_) * dt_; }

  void effort(const std_msgs::Float64MultiArray& e) {
    const Model& m = *model_;
    if (static_cast<int>(e.data.size()) != m.armDofs()) {
      ROS_WARN_THROTTLE(1.0, "omniwbc_sim: arm_effort_command has %zu entries, the arm %d", e.data.size(), m.armDofs());
      return;
    }
    for (int j = 0; j < m.armDofs(); ++j) {
      const double t = e.data[static_cast<std::size_t>(j)];
      tau_[m.n_base + j] = std::isfinite(t) ? t : 0.0;
    }
    commanded_ = true;
    fresh_command_ = true;
    if (waiting_) {  // ~lockstep: the tick came before the command
      waiting_ = false;
      advance();
    }
  }

  void cmdVel(const geometry_msgs::Twist& t) {
    const Eigen::Vector3d v(t.linear.x, t.linear.y, t.angular.z);
    if (!v.allFinite()) {  // not a command: the last one ages, and the watchdog stops the base
      ROS_WARN_THROTTLE(1.0, "omniwbc_sim: cmd_vel with a non-finite entry dropped");
      return;
    }
    twist_V_ = v;
    last_cmd_time_ = time();
  }

  bool applyWrench(omniwbc_msgs::ApplyWrench::Request& req, omniwbc_msgs::ApplyWrench::Response& res) {
    const Model& m = *model_;
    int body = m.frames[static_cast<std::size_t>(m.tool_frame)].body;
    Vec3 point = m.frames[static_cast<std::size_t>(m.tool_frame)].placement.p;
    if (!req.link.empty()) {
      // A link (body) of the robot, or a frame on one (the point in the frame's axes).
      body = m.bodyId(req.link);
      point = toVec3(req.point);
      if (body < 0) {
        const int f = m.frameId(req.link);
        if (f < 0) {
          res.success = false;
          res.message = "unknown link or frame '" + req.link + "' (its frames: " + m.frameNames() + ")";
          return true;
        }
        const Frame& frame = m.frames[static_cast<std::size_t>(f)];
        body = frame.body;
        point = frame.placement.act(point);
      }
    }
    Vec6 w;
    w << req.wrench.force.x, req.wrench.force.y, req.wrench.force.z, req.wrench.torque.x, req.wrench.torque.y,
        req.wrench.torque.z;
    if (!w.allFinite() || !point.allFinite() || !(req.duration >= 0)) {
      res.success = false;
      res.message = "non-finite wrench or point, or negative duration";
      return true;
    }
    push_ = AppliedWrench{body, point, w};
    push_end_ = time() + req.duration;
    res.success = true;
    res.message = "ok";
    return true;
  }

  bool publishOdometry(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    odometry_on_ = req.data;
    res.success = true;
    res.message = odometry_on_ ? "odometry on" : "odometry off";
    return true;
  }

  void step(const ros::SteadyTimerEvent&) { advance(); }

  void advance() {
    const Model& m = *model_;
    Engine& engine = sim_->engine();
    // After an engine fault the robot is stopped for good: the time runs, no
    // state is published.
    if (!fault_.empty()) {
      ROS_ERROR_THROTTLE(5.0, "omniwbc_sim: stopped after the engine fault: %s", fault_.c_str());
      ++steps_;
      publishClock();
      return;
    }
    // The robot waits at its start state (brakes on) until the first arm
    // command: the time runs, the state does not move.
    if (!commanded_) {
      ++steps_;
      publish();
      return;
    }
    // ~lockstep: the step waits for a command sent after the last state (a
    // controller with ~trigger joint_states), as in the library's Simulator,
    // and is taken when it arrives; after ~command_timeout without one it
    // steps on the last command.
    if (lockstep_ && !fresh_command_ && (ros::WallTime::now() - last_publish_).toSec() <= command_timeout_) {
      waiting_ = true;
      return;
    }
    waiting_ = fresh_command_ = false;
    // The base command in V: rates in S for the Plant's base loop, wheel
    // speeds (eq. 2.30) for MuJoCo's wheel servos. Its age in simulated time
    // goes to the engine, whose base watchdog (plant.base_command_timeout)
    // slows a stale command to rest at plant.base_stop_deceleration.
    const Eigen::Vector3d& twist = twist_V_;
    const Eigen::Vector3d rates = baseRatesFromBodyTwist(engine.q()[2], twist);
    if (wheelSpeedsFromBodyTwist(m, twist, wheel_speeds_) != Status::Ok) wheel_speeds_.setZero();
    // The push: J^T F on the model's truth for the Plant, the wrench itself
    // for MuJoCo's bodies.
    tau_ext_.setZero();
    std::size_t n_push = 0;
    if (time() < push_end_) {
      n_push = 1;
      if (forwardKinematics(m, *data_, engine.q()) != Status::Ok ||
          wrenchTorques(m, *data_, push_.body, push_.point, push_.wrench, tau_ext_) != Status::Ok)
        tau_ext_.setZero();
    }
    const EngineInput in{tau_, rates, wheel_speeds_, tau_ext_, &push_, n_push, time() - last_cmd_time_};
    const Status s = engine.step(in);
    ++steps_;
    checkWarnings();
    if (s != Status::Ok) {
      fail(std::string("the ") + engine.name() + " engine failed at t = " + std::to_string(time()) + " s (" +
           toString(s) + ")" + (engine.faultMessage().empty() ? "" : ": " + engine.faultMessage()));
      publishClock();
      return;
    }
    publish();
  }

  void fail(const std::string& why) {
    fault_ = why;
    ROS_ERROR("omniwbc_sim: %s; the robot stops publishing its state", why.c_str());
  }

  void checkWarnings() {
    std::string text;
    if (const long n = sim_->newWarnings(text); n > 0)
      ROS_ERROR_THROTTLE(1.0, "omniwbc_sim: MuJoCo warning (%ld new): %s", n, text.c_str());
  }

  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(time());
    clock_pub_.publish(c);
  }

  void publish() {
    const Model& m = *model_;
    const Engine& engine = sim_->engine();
    const Eigen::VectorXd& q = engine.sensedQ();
    const Eigen::VectorXd& qd = engine.sensedQd();
    sim_->appliedArmTorques(torques_);
    // Before the first command the brakes hold the arm: the joint torque
    // sensors (a Panda's measure the link side) read the gravity load, not the
    // motors' zero, so an observer fed joint_states' effort sees no contact.
    if (!commanded_ && gravityTorques(m, *data_, engine.q()) == Status::Ok)
      for (int j = 0; j < m.armDofs(); ++j) torques_[static_cast<std::size_t>(j)] = data_->gravity[m.n_base + j];
    // Never a NaN on a topic: a non-finite state is an engine fault.
    if (!q.allFinite() || !qd.allFinite() || !engine.q().allFinite() || !allFinite(torques_)) {
      fail(std::string("the ") + engine.name() + " engine gave a non-finite state at t = " + std::to_string(time()) +
           " s");
      publishClock();
      return;
    }
    // On sim time the simulated instant; on wall time (use_sim_time false) the
    // wall clock, as a robot's driver stamps (robot_state_publisher and tf2
    // refuse stamps of the year 1970).
    const ros::Time stamp = ros::Time::isSimTime() ? ros::Time(time()) : ros::Time::now();
    publishClock();
    js_.header.stamp = stamp;
    for (int j = 0; j < m.armDofs(); ++j) {
      js_.position[static_cast<std::size_t>(j)] = q[m.n_base + j];
      js_.velocity[static_cast<std::size_t>(j)] = qd[m.n_base + j];
    }
    js_.effort = torques_;
    js_pub_.publish(js_);
    last_publish_ = ros::WallTime::now();
    const double phi = q[2];
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(phi, Vec3::UnitZ()));
    ++count_;
    if (odometry_on_ && count_ % odom_every_ == 0) {
      // The twist in V: the base rates in S (MuJoCo: the chassis' measured
      // velocity, the angular rate about the world's z) rotated by -phi.
      const Eigen::Vector3d v = bodyTwistFromBaseRates(phi, qd.head<3>());
      odom_.header.stamp = stamp;
      odom_.pose.pose = toPose(Vec3(q[0], q[1], 0.0), yaw);
      odom_.twist.twist.linear.x = v[0];
      odom_.twist.twist.linear.y = v[1];
      odom_.twist.twist.angular.z = v[2];
      odom_pub_.publish(odom_);
    }
    if (count_ % tf_every_ == 0) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = "odom";
      t.child_frame_id = odom_.child_frame_id;
      t.transform = toTransform(Vec3(q[0], q[1], m.base_height), yaw);
      tf_.sendTransform(t);
      geometry_msgs::PoseStamped p;
      p.header.stamp = stamp;
      p.header.frame_id = "odom";
      if (forwardKinematics(m, *data_, engine.q()) == Status::Ok) {
        p.pose = toPose(data_->oMf[static_cast<std::size_t>(m.tool_frame)]);
        tool_pub_.publish(p);
      }
      SE3 X;
      if (sim_->enginePose(m.tool_frame, X) && X.p.allFinite() && X.R.allFinite()) {
        p.pose = toPose(X);
        engine_tool_pub_.publish(p);
      }
    }
  }

  ros::NodeHandle nh_, pnh_;
  ModelPtr model_;
  std::unique_ptr<SimEngine> sim_;
  std::unique_ptr<Data> data_;
  double dt_ = 1e-3;
  long steps_ = 0;
  Eigen::VectorXd tau_, tau_ext_, wheel_speeds_;
  std::vector<double> torques_;
  Eigen::Vector3d twist_V_ = Eigen::Vector3d::Zero();
  double last_cmd_time_ = -std::numeric_limits<double>::infinity();  // s of simulated time: none yet
  double command_timeout_ = 0.1;
  int odom_every_ = 1, tf_every_ = 10;
  AppliedWrench push_;
  double push_end_ = -1;
  bool odometry_on_ = true, commanded_ = false, lockstep_ = false, fresh_command_ = false, waiting_ = false;
  ros::WallTime last_publish_;
  std::string fault_;
  long count_ = 0;
  sensor_msgs::JointState js_;
  nav_msgs::Odometry odom_;
  ros::Publisher js_pub_, odom_pub_, clock_pub_, tool_pub_, engine_tool_pub_;
  ros::Subscriber effort_sub_, cmd_vel_sub_;
  ros::ServiceServer wrench_srv_, odom_srv_;
  ros::SteadyTimer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  return omniwbc::ros_adapter::runNode<omniwbc::ros_adapter::SimNode>(argc, argv, "omniwbc_sim");
}
