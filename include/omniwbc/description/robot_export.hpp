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

/// URDF text of the model; unlimited values are written as +-1e9 (position) or 0 (effort, velocity).
std::string exportUrdf(const Model& model);

}  // namespace omniwbc
