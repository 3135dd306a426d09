// omniwbc_sim: the built-in plant as the robot, in real time (docs/ros.md).
// It publishes what a real RB-KAIROS+ with a torque-controlled arm publishes
// and takes the same commands:
// out: /joint_states (the arm joints), odom (nav_msgs/Odometry, the base pose
//      in S and its twist in V), /tf (odom -> chassis), /clock (use_sim_time),
//      ~tool_pose (geometry_msgs/PoseStamped, the true tool pose: for tests)
// in:  arm_effort_command (std_msgs/Float64MultiArray), cmd_vel (geometry_msgs/Twist in V)
// srv: ~apply_wrench (omniwbc_msgs/ApplyWrench: a push), ~publish_odometry
//      (std_srvs/SetBool: stop or restart the odometry, to test a watchdog)
// The base follows cmd_vel through the plant's velocity loop and stops when no
// command came for ~command_timeout (the base controller's own watchdog).
#include <cmath>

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
#include "omniwbc/sim/plant.hpp"
#include "ros_conversions.hpp"

namespace omniwbc::ros_adapter {
namespace {

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
    const Scenario sc = loadScenarioParam(pnh_);
    model_ = sc.model;
    const Model& m = *model_;
    PlantConfig pc = sc.plant;
    plant_ = std::make_unique<Plant>(model_, pc);
    if (plant_->reset(sc.q0, sc.qd0) != Status::Ok) throw Error(sc.source, "the plant refused the start state");
    data_ = std::make_unique<Data>(m);
    tau_ = Eigen::VectorXd::Zero(m.nv);
    tau_ext_ = Eigen::VectorXd::Zero(m.nv);
    pnh_.param("command_timeout", command_timeout_, 0.1);
    pnh_.param("odometry_every", odom_every_, 1);
    pnh_.param("tf_every", tf_every_, 10);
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
    effort_sub_ = nh_.subscribe("arm_effort_command", 1, &SimNode::effort, this, ros::TransportHints().tcpNoDelay());
    cmd_vel_sub_ = nh_.subscribe("cmd_vel", 1, &SimNode::cmdVel, this, ros::TransportHints().tcpNoDelay());
    wrench_srv_ = pnh_.advertiseService("apply_wrench", &SimNode::applyWrench, this);
    odom_srv_ = pnh_.advertiseService("publish_odometry", &SimNode::publishOdometry, this);
    publish();
    timer_ = nh_.createSteadyTimer(ros::WallDuration(pc.dt), &SimNode::step, this);
    ROS_INFO("omniwbc_sim: %s from %s, dt %.4f s, in real time", m.name.c_str(), sc.source.c_str(), pc.dt);
  }

 private:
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
  }

  void cmdVel(const geometry_msgs::Twist& t) {
    twist_V_ = Eigen::Vector3d(t.linear.x, t.linear.y, t.angular.z);
    if (!twist_V_.allFinite()) twist_V_.setZero();
    last_cmd_ = ros::WallTime::now();
  }

  bool applyWrench(omniwbc_msgs::ApplyWrench::Request& req, omniwbc_msgs::ApplyWrench::Response& res) {
    const Model& m = *model_;
    int body = m.frames[static_cast<std::size_t>(m.tool_frame)].body;
    Vec3 point = m.frames[static_cast<std::size_t>(m.tool_frame)].placement.p;
    if (!req.link.empty()) {
      body = m.bodyId(req.link);
      if (body < 0) {
        res.success = false;
        res.message = "unknown link '" + req.link + "'";
        return true;
      }
      point = toVec3(req.point);
    }
    wrench_body_ = body;
    wrench_point_ = point;
    wrench_ << req.wrench.force.x, req.wrench.force.y, req.wrench.force.z, req.wrench.torque.x, req.wrench.torque.y,
        req.wrench.torque.z;
    if (!wrench_.allFinite() || !(req.duration >= 0)) {
      wrench_.setZero();
      res.success = false;
      res.message = "non-finite wrench or negative duration";
      return true;
    }
    wrench_end_ = plant_->time() + req.duration;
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

  void step(const ros::SteadyTimerEvent&) {
    const Model& m = *model_;
    // The robot waits at its start state (brakes on) until the first arm
    // command: the time runs, the state does not move.
    if (!commanded_) {
      publish();
      return;
    }
    // Base rates in S from the twist in V; zero after the command timeout.
    const double phi = plant_->q()[2];
    Eigen::Vector3d rates = Eigen::Vector3d::Zero();
    if ((ros::WallTime::now() - last_cmd_).toSec() <= command_timeout_)
      rates << std::cos(phi) * twist_V_[0] - std::sin(phi) * twist_V_[1],
          std::sin(phi) * twist_V_[0] + std::cos(phi) * twist_V_[1], twist_V_[2];
    tau_ext_.setZero();
    if (plant_->time() < wrench_end_ && forwardKinematics(m, *data_, plant_->q()) == Status::Ok &&
        wrenchTorques(m, *data_, wrench_body_, wrench_point_, wrench_, tau_ext_) != Status::Ok)
      tau_ext_.setZero();
    if (plant_->step(tau_, rates, tau_ext_) != Status::Ok) {
      ROS_ERROR_THROTTLE(1.0, "omniwbc_sim: the plant diverged at t = %.3f s; holding", plant_->time());
      return;
    }
    publish();
  }

  void publish() {
    const Model& m = *model_;
    const Eigen::VectorXd& q = plant_->q();
    const Eigen::VectorXd& qd = plant_->qd();
    const ros::Time stamp(plant_->time());
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_pub_.publish(c);
    js_.header.stamp = stamp;
    for (int j = 0; j < m.armDofs(); ++j) {
      js_.position[static_cast<std::size_t>(j)] = q[m.n_base + j];
      js_.velocity[static_cast<std::size_t>(j)] = qd[m.n_base + j];
      js_.effort[static_cast<std::size_t>(j)] = plant_->appliedTorque()[m.n_base + j];
    }
    js_pub_.publish(js_);
    const double phi = q[2];
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(phi, Vec3::UnitZ()));
    ++count_;
    if (odometry_on_ && count_ % odom_every_ == 0) {
      odom_.header.stamp = stamp;
      odom_.pose.pose = toPose(Vec3(q[0], q[1], 0.0), yaw);
      odom_.twist.twist.linear.x = std::cos(phi) * qd[0] + std::sin(phi) * qd[1];  // in V
      odom_.twist.twist.linear.y = -std::sin(phi) * qd[0] + std::cos(phi) * qd[1];
      odom_.twist.twist.angular.z = qd[2];
      odom_pub_.publish(odom_);
    }
    if (count_ % tf_every_ == 0) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = "odom";
      t.child_frame_id = odom_.child_frame_id;
      t.transform = toTransform(Vec3(q[0], q[1], m.base_height), yaw);
      tf_.sendTransform(t);
      if (forwardKinematics(m, *data_, q) == Status::Ok) {
        geometry_msgs::PoseStamped p;
        p.header.stamp = stamp;
        p.header.frame_id = "odom";
        p.pose = toPose(data_->oMf[static_cast<std::size_t>(m.tool_frame)]);
        tool_pub_.publish(p);
      }
    }
  }

  ros::NodeHandle nh_, pnh_;
  ModelPtr model_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd tau_, tau_ext_;
  Eigen::Vector3d twist_V_ = Eigen::Vector3d::Zero();
  ros::WallTime last_cmd_;
  double command_timeout_ = 0.1;
  int wrench_body_ = 0, odom_every_ = 1, tf_every_ = 10;
  Vec3 wrench_point_ = Vec3::Zero();
  Vec6 wrench_ = Vec6::Zero();
  double wrench_end_ = -1;
  bool odometry_on_ = true, commanded_ = false;
  long count_ = 0;
  sensor_msgs::JointState js_;
  nav_msgs::Odometry odom_;
  ros::Publisher js_pub_, odom_pub_, clock_pub_, tool_pub_;
  ros::Subscriber effort_sub_, cmd_vel_sub_;
  ros::ServiceServer wrench_srv_, odom_srv_;
  ros::SteadyTimer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  ros::init(argc, argv, "omniwbc_sim");
  try {
    omniwbc::ros_adapter::SimNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const omniwbc::Error& e) {
    ROS_FATAL("omniwbc_sim: %s", e.what());
    return 2;
  }
  return 0;
}
