#pragma once
// Preallocated workspace of the kinematic and dynamic algorithms: sized once
// from a Model, never resized by an algorithm (zero heap allocations per call).
#include <vector>

#include <Eigen/Cholesky>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"
#include "omniwbc/spatial/motion.hpp"

namespace omniwbc {

struct Data {
  explicit Data(const Model& model);

  std::vector<SE3> oMi;      ///< body frames in S
  std::vector<SE3> oMf;      ///< named frames in S
  std::vector<Vec3> axis;    ///< joint axes in S
  std::vector<Vec3> omega;   ///< angular velocity of each body, in S
  std::vector<Vec3> vel;     ///< linear velocity of each body-frame origin, in S
  Matrix6X J;                ///< scratch Jacobian (6 x nv)

  // Dynamics (spatial quantities in S axes about the fixed point `ref`).
  Vec3 ref = Vec3::Zero();            ///< reference point: where the chassis is at this instant
  std::vector<Vec6> S;                ///< joint motion subspaces
  std::vector<Vec6> v, a, f;          ///< body velocities, accelerations, forces
  std::vector<Vec6> Sdot;             ///< time derivatives of S
  std::vector<Vec6> w, wd;            ///< scratch of coriolisProduct (J_i y, J-dot_i y)
  std::vector<Vec6> w2, wd2, f2;      ///< scratch of coriolisProduct2's second product
  std::vector<Vec6> w3, wd3, f3;      ///< scratch of coriolisProduct3's third product
  std::vector<SpatialInertia> Iw;     ///< body inertias
  std::vector<SpatialInertia> Ic;     ///< composite (subtree) inertias
  std::vector<Mat6> Bc;               ///< composite Coriolis factors (coriolisMatrix)
  std::vector<Mat6> Ic6;              ///< composite inertias as matrices (coriolisMatrix)
  Eigen::MatrixXd M;                  ///< mass matrix (eq. 2.47)
  Eigen::MatrixXd C;                  ///< Coriolis matrix, Christoffel-consistent
  Eigen::VectorXd tau;                ///< inverse dynamics result
  Eigen::VectorXd bias;               ///< C q-dot + g
  Eigen::VectorXd gravity;            ///< g(q)
  Eigen::VectorXd qdd;                ///< forward dynamics result
  Eigen::VectorXd tmp;                ///< scratch (nv)
  Eigen::MatrixXd M_factor;           ///< forwardDynamics: L of M = L L^T (lower triangle)
  Eigen::VectorXd M_inv_diag;         ///< forwardDynamics: 1 / diag(L)
  Vec6 jdot_qd = Vec6::Zero();        ///< computeAllTerms: J-dot q-dot of the frame
};

/// Entry check (Pinocchio's model.check(data)): Ok when `data` was made for a
/// model of this size (every workspace sized for nv bodies and the model's
/// frames) and the model's own arrays agree with nv; InvalidSize otherwise.
/// The algorithms assume it; call it once after building the pair.
Status check(const Model& model, const Data& data) noexcept;

}  // namespace omniwbc
