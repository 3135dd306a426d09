#pragma once
// Reading motion logs for inertial identification (docs/identification.md).
#include <string>
#include <vector>

#include "omniwbc/identification/inertial_identification.hpp"

namespace omniwbc {

/// Reads a CSV log (header: t, q0.., qd0.., qdd0.., tau0.. or, for the base,
/// w0..w(n_w-1) wheel torques instead of tau0..tau2). Throws omniwbc::Error
/// naming the file and line.
std::vector<MotionSample> loadMotionLog(const Model& model, const std::string& path);

}  // namespace omniwbc
