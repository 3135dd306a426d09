#pragma once
// Conversions between omniwbc's Eigen types and ROS messages (C++17), and the
// loading of the scenario file both nodes share (docs/ros.md).
#include <string>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <ros/node_handle.h>

#include "omniwbc/control/pose_error.hpp"
#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc::ros_adapter {

geometry_msgs::Pose toPose(const Vec3& p, const Eigen::Quaterniond& q);
geometry_msgs::Pose toPose(const SE3& X);
geometry_msgs::Transform toTransform(const Vec3& p, const Eigen::Quaterniond& q);
Vec3 toVec3(const geometry_msgs::Point& p);
/// Normalised; identity for a zero quaternion (the caller checks finiteness).
Eigen::Quaterniond toQuaternion(const geometry_msgs::Quaternion& q);
/// Yaw of a rotation about z (the planar base's phi).
double yawOf(const geometry_msgs::Quaternion& q);

/// The scenario of the ~scenario parameter (a file, and ~variant), or the
/// embedded default robot's whole-body scenario; throws omniwbc::Error.
Scenario loadScenarioParam(const ros::NodeHandle& pnh);

}  // namespace omniwbc::ros_adapter
