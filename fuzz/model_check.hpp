#pragma once
// What a loaded robot must give (docs/robot-format.md: every number finite and
// in its range): a workspace that fits, and finite kinematics and dynamics at
// the zero configuration at rest.
#include "fuzz_common.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/model/data.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc::fuzz {

inline void checkLoadedModel(const Model& m) {
  require(m.nv > 0, "a loaded model has no joint");
  Data data(m);
  require(check(m, data) == Status::Ok, "a loaded model does not fit its workspace");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
  const int frame = m.tool_frame >= 0 ? m.tool_frame : 0;
  const Status s = computeAllTerms(m, data, q, qd, frame);
  require(s == Status::Ok, "computeAllTerms at q = 0 fails on a loaded model:", toString(s));
  require(finite(data.M) && finite(data.bias) && finite(data.gravity), "non-finite M or g at q = 0 of a loaded model");
}

}  // namespace omniwbc::fuzz
