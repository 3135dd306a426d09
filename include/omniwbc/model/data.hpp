#pragma once
// Preallocated workspace of the kinematic and dynamic algorithms: sized once
// from a Model, never resized by an algorithm (zero heap allocations per call).
#include <vector>

#include "omniwbc/model/model.hpp"

namespace omniwbc {

struct Data {
  explicit Data(const Model& model);

  std::vector<SE3> oMi;      ///< body frames in S
  std::vector<SE3> oMf;      ///< named frames in S
  std::vector<Vec3> axis;    ///< joint axes in S
  std::vector<Vec3> omega;   ///< angular velocity of each body, in S
  std::vector<Vec3> vel;     ///< linear velocity of each body-frame origin, in S
  Matrix6X J;                ///< scratch Jacobian (6 x nv)
};

}  // namespace omniwbc
