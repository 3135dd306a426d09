#pragma once
// Writing a loaded robot back out: MJCF for MuJoCo (the base as slide x,
// slide y, hinge z) and URDF. Both carry every body's inertial and every named
// frame (as a site / a fixed child link).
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
};

/// Throws omniwbc::Error if the model has no wheels or the options are out of range.
std::string exportMjcfMecanum(const Model& model, const MecanumMjcfOptions& options = {});

/// URDF text of the model; unlimited values are written as +-1e9 (position) or 0 (effort, velocity).
std::string exportUrdf(const Model& model);

}  // namespace omniwbc
