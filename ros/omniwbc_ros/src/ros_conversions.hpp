#pragma once
// Conversions between omniwbc's Eigen types and ROS messages (C++17), and the
// loading of the scenario file both nodes share (docs/ros.md).
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Vector3.h>
#include <ros/node_handle.h>
#include <ros/ros.h>

#include "omniwbc/control/pose_error.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc::ros_adapter {

geometry_msgs::Pose toPose(const Vec3& p, const Eigen::Quaterniond& q);
geometry_msgs::Pose toPose(const SE3& X);
geometry_msgs::Transform toTransform(const Vec3& p, const Eigen::Quaterniond& q);
Vec3 toVec3(const geometry_msgs::Point& p);
geometry_msgs::Point toPoint(const Vec3& p);
geometry_msgs::Vector3 toVector3(const Vec3& v);
/// Normalised; identity for a zero quaternion (the caller checks finiteness).
Eigen::Quaterniond toQuaternion(const geometry_msgs::Quaternion& q);
/// Yaw of a rotation about z (the planar base's phi).
double yawOf(const geometry_msgs::Quaternion& q);

/// The robot's state as the nodes read it: the arm joints by name from
/// sensor_msgs/JointState and the base from nav_msgs/Odometry (pose in S, twist
/// in the child frame V), as q = [x_v, y_v, phi_v, q_a] and its rates in S
/// (eq. 2.27), the yaw unwrapped. A message with a non-finite value, or a
/// joint state without every arm joint's position and velocity, is dropped:
/// q keeps its last good value, the message's receipt time is not refreshed
/// (a watchdog sees the input stale) and valid() is false until a good one.
class RobotStateInput {
 public:
  RobotStateInput(const Model& model, std::string node_name);
  bool jointStates(const sensor_msgs::JointState& js);  ///< true when taken
  bool odometry(const nav_msgs::Odometry& o);           ///< true when taken
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  /// nv, the arm rows from the last joint state's `effort` (base rows 0): the
  /// measured joint torques, for the observer. effortValid(): the last joint
  /// state had a finite effort for every arm joint.
  const Eigen::VectorXd& effort() const { return effort_; }
  bool effortValid() const { return effort_ok_; }
  /// Both inputs seen at least once.
  bool complete() const { return have_js_ && have_odom_; }
  /// complete(), and the last message of each was taken.
  bool valid() const { return complete() && js_ok_ && odom_ok_; }
  ros::WallTime lastJointStates() const { return last_js_; }
  ros::WallTime lastOdometry() const { return last_odom_; }

 private:
  int n_base_;
  std::string node_;
  std::vector<std::string> arm_names_;
  std::vector<int> slot_;  // per arm joint: its index in the last message
  Eigen::VectorXd q_, qd_, effort_;
  bool effort_ok_ = false;
  bool have_js_ = false, have_odom_ = false, js_ok_ = true, odom_ok_ = true;
  ros::WallTime last_js_, last_odom_;
};

/// The scenario of the ~scenario parameter (a file, and ~variant), or the
/// embedded default robot's whole-body scenario; throws omniwbc::Error.
Scenario loadScenarioParam(const ros::NodeHandle& pnh);

/// With ~robot_description set to the name of a parameter that holds a URDF
/// (e.g. /robot_description): the scenario's model replaced by that robot (its
/// kinematics and inertias), which must have the scenario robot's joints, in
/// its order; the scenario keeps its gains, limits and start state. Throws
/// omniwbc::Error naming the parameter and the mismatch.
void applyRobotDescriptionParam(const ros::NodeHandle& pnh, Scenario& scenario);

/// main() of a node: ros::init, Node{nh, ~} and ros::spin; an omniwbc::Error
/// from its set-up is a ROS_FATAL naming it, and exit code 2.
template <typename Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  // Held across the try: when the node's last NodeHandle goes, roscpp shuts
  // down, and with it rosconsole, and the ROS_FATAL below would print nothing.
  ros::NodeHandle nh;
  try {
    Node node{nh, ros::NodeHandle("~")};
    ros::spin();
  } catch (const Error& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 2;
  }
  return 0;
}

}  // namespace omniwbc::ros_adapter
