#pragma once
// Whole-body rigid-body dynamics (section 2.3), recursive spatial-vector
// algorithms on the kinematic tree:
//   M(q) q-dd + C(q, q-d) q-d + g(q) = tau + tau_ext          (eqs. 2.47, 3.1)
// All functions are allocation-free and exception-free; results go to Data.
// They update the body placements data.oMi (not the frames data.oMf).
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

using VecRef = Eigen::Ref<const Eigen::VectorXd>;

/// Mass matrix by the composite-rigid-body algorithm -> data.M (symmetric, full).
Status crba(const Model& model, Data& data, const VecRef& q) noexcept;

/// Inverse dynamics by recursive Newton-Euler -> data.tau = M qdd + C qd + g.
Status rnea(const Model& model, Data& data, const VecRef& q, const VecRef& qd, const VecRef& qdd) noexcept;

/// Bias forces -> data.bias = C(q, qd) qd + g(q).
Status nonLinearEffects(const Model& model, Data& data, const VecRef& q, const VecRef& qd) noexcept;

/// Gravity torques -> data.gravity = g(q).
Status gravityTorques(const Model& model, Data& data, const VecRef& q) noexcept;

/// Coriolis matrix -> data.C, with C qd = bias - g, M-dot - 2C skew-symmetric and
/// Christoffel symmetry C(q, x) y = C(q, y) x.
Status coriolisMatrix(const Model& model, Data& data, const VecRef& q, const VecRef& qd) noexcept;

/// out = C(q, qd) y without forming C (the same Christoffel-consistent C as
/// coriolisMatrix), in O(n): C y = sum_i J_i^T (I_i J-dot_i y + B_i J_i y).
/// Needs computeAllTerms (or rnea/nonLinearEffects) at (q, qd) first; out has nv entries.
Status coriolisProduct(const Model& model, Data& data, const VecRef& y, Eigen::Ref<Eigen::VectorXd> out) noexcept;
/// out1 = C(q, qd) y1 and out2 = C(q, qd) y2 in one pass (cheaper than two
/// coriolisProduct calls: the per-body momenta are shared).
Status coriolisProduct2(const Model& model, Data& data, const VecRef& y1, const VecRef& y2,
                        Eigen::Ref<Eigen::VectorXd> out1, Eigen::Ref<Eigen::VectorXd> out2) noexcept;
/// Three products in one pass.
Status coriolisProduct3(const Model& model, Data& data, const VecRef& y1, const VecRef& y2, const VecRef& y3,
                        Eigen::Ref<Eigen::VectorXd> out1, Eigen::Ref<Eigen::VectorXd> out2,
                        Eigen::Ref<Eigen::VectorXd> out3) noexcept;
/// Forward dynamics -> data.qdd = M^-1 (tau + tau_ext - C qd - g). Also leaves
/// data.M, data.M_factor (its Cholesky factor) and data.bias. Singular if M is not positive definite.
Status forwardDynamics(const Model& model, Data& data, const VecRef& q, const VecRef& qd, const VecRef& tau,
                       const VecRef& tau_ext) noexcept;

/// tau_ext = J^T F for a wrench F = [force; moment about the point] in S applied at
/// a point fixed on a body (needs forwardKinematics). tau_ext has nv entries.
Status wrenchTorques(const Model& model, Data& data, int body, const Vec3& point, const Vec6& wrench,
                     Eigen::Ref<Eigen::VectorXd> tau_ext) noexcept;

/// One pass for the controller: body placements, the frame's placement
/// (data.oMf[frame] only), its Jacobian (data.J, in S) and J-dot q-dot
/// (data.jdot_qd, in S), M, bias = C qd + g and g. with_bias = false skips the
/// bias (RNEA's force passes; data.bias is then not updated).
Status computeAllTerms(const Model& model, Data& data, const VecRef& q, const VecRef& qd, int frame,
                       bool with_bias = true) noexcept;

/// Kinetic energy, summed link by link from COM velocities (needs forwardKinematics with qd).
double kineticEnergy(const Model& model, const Data& data) noexcept;

}  // namespace omniwbc
