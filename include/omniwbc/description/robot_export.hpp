#pragma once
// Writing a loaded robot back out: MJCF for MuJoCo (the base as slide x,
// slide y, hinge z) and URDF. Both carry every body's inertial and every named
// frame (as a site / a fixed child link).
#include <string>

#include "omniwbc/model/model.hpp"

namespace omniwbc {

struct MjcfOptions {
  double timestep = 0.001;
  bool joint_limits = true;  ///< write the joints' position ranges
};

/// MJCF text of the model: one body per omniwbc body (names kept), a site per frame.
std::string exportMjcf(const Model& model, const MjcfOptions& options = {});

/// The physics model of docs/mujoco.md: a floor, the chassis on a free joint,
/// every mecanum wheel a hub (hinge about y_V) carrying passive rollers whose
/// axes sit at the roller angle, so the base moves only through wheel-floor
/// contact; the arm with capsule collision shapes; wheel velocity servos and
/// arm torque motors; the implicit integrator.
struct MecanumMjcfOptions {
  double timestep = 0.001;
  int rollers_per_wheel = 12;
  double roller_radius_fraction = 0.25;  ///< roller radius / wheel radius
  double roller_mass_fraction = 0.3;     ///< share of the wheel mass in its rollers
  double friction = 1.0;                 ///< roller-floor sliding friction coefficient
  double wheel_time_constant = 0.01;     ///< s: sets the servo gain kv = J_wheel / T
  double wheel_torque_max = 0.0;         ///< N m per wheel, 0 = unlimited
  /// MuJoCo's implicit integrator (default), or semi-implicit Euler (about 3x
  /// faster; stable here because the wheel servos are then joint damping,
  /// which Euler treats implicitly, plus a motor: needs wheel_torque_max = 0).
  enum class Integrator { Implicit, Euler } integrator = Integrator::Implicit;
  double link_radius = 0.05;             ///< m, the arm's capsules
  int image_width = 960, image_height = 540;  ///< offscreen buffer for rendering
  bool joint_limits = true;
};

/// Names the mecanum MJCF gives to what is not an omniwbc body or joint.
struct MecanumMjcfNames {
  static constexpr const char* kFreeJoint = "base_free";
  static constexpr const char* kFloor = "floor";
  /// Roller k of a wheel: "<wheel>_roller<k>".
  static std::string roller(const std::string& wheel, int k) { return wheel + "_roller" + std::to_string(k); }
};

/// Throws omniwbc::Error if the model has no wheels or the options are out of range.
std::string exportMjcfMecanum(const Model& model, const MecanumMjcfOptions& options = {});

/// URDF text of the model; unlimited values are written as +-1e9 (position) or 0 (effort, velocity).
std::string exportUrdf(const Model& model);

}  // namespace omniwbc
