#pragma once
// Writing a loaded robot back out: MJCF for MuJoCo (the base as slide x,
// slide y, hinge z) and URDF (for robot_state_publisher and rviz: with the
// physics model's shapes as visuals, optionally rooted at the chassis). Both
// carry every body's inertial and every named frame (as a site / a fixed child link).
#include <string>

#include "omniwbc/model/model.hpp"
#include "omniwbc/sim/roller_model.hpp"

namespace omniwbc {

struct MjcfOptions {
  double timestep = 0.001;
  bool joint_limits = true;  ///< write the joints' position ranges
};

/// MJCF text of the model: one body per omniwbc body (names kept), a site per frame.
std::string exportMjcf(const Model& model, const MjcfOptions& options = {});

/// The physics model of docs/mujoco.md (options: sim/roller_model.hpp).
using MecanumMjcfOptions = RollerModelOptions;

/// Names the mecanum MJCF gives to what is not an omniwbc body or joint.
struct MecanumMjcfNames {
  static constexpr const char* kFreeJoint = "base_free";
  static constexpr const char* kFloor = "floor";
  /// Roller k of a wheel: "<wheel>_roller<k>".
  static std::string roller(const std::string& wheel, int k) { return wheel + "_roller" + std::to_string(k); }
  /// An obstacle's body "obstacle_<name>" and a human one's slide joint "obstacle_<name>_slide".
  static std::string obstacleBody(const std::string& name) { return "obstacle_" + name; }
  static std::string obstacleJoint(const std::string& name) { return "obstacle_" + name + "_slide"; }
};

/// Throws omniwbc::Error if the model has no wheels or the options are out of range.
std::string exportMjcfMecanum(const Model& model, const MecanumMjcfOptions& options = {});

/// What exportUrdfWith writes (docs/ros.md).
struct UrdfOptions {
  /// Root the robot at the chassis link (body_names[Model::kChassisBody]), without
  /// world and the planar base joints base_x, base_y, base_yaw: for ROS, where the
  /// odom -> chassis transform places the base. Frames on the base's massless
  /// carriers (bodies 0 and 1) are then left out.
  bool floating_base = false;
  /// A <visual> per geom of the MJCF physics model (exportMjcfMecanum with `shapes`;
  /// for a robot without wheels, the arm's capsules alone), in the same place and
  /// colour; a capsule becomes a cylinder and two spheres.
  bool visuals = true;
  MecanumMjcfOptions shapes;  ///< link_radius, rollers: the physics model whose geoms are drawn
};

/// URDF text of the model with the default UrdfOptions (planar base from "world", visuals).
/// Unlimited values are written as +-1e9 (position) or 0 (effort, velocity).
std::string exportUrdf(const Model& model);
/// URDF text of the model as `options` ask. Throws omniwbc::Error for floating_base
/// on a model without a mobile base, or when the physics model cannot be built.
std::string exportUrdfWith(const Model& model, const UrdfOptions& options);

}  // namespace omniwbc
