#pragma once
// The generalized-momentum observer of the external joint torques (De Luca and
// Mattone 2005; Haddadin, De Luca, Albu-Schaeffer, IEEE T-RO 2017, sec. IV),
// on the torque-controlled (arm) coordinates of a mobile manipulator, and the
// external wrench at a frame from its residual. Built once (allocates), then
// update() each control cycle: allocation-free, noexcept (docs/control.md,
// "External-force observer").
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc {

/// The residual r of the arm rows a = n_base .. nv-1 of the whole-body momentum
/// p = M(q) q-dot. From M q-ddot + C q-dot + g = tau + tau_ext and M-dot = C + C^T:
///     p-dot_a = tau_a + (C^T q-dot - g)_a + tau_ext,a,
/// exact on the arm rows even while the (velocity-controlled) base moves, since
/// the wheels' unknown forces act on the base rows only. In discrete time at dt:
///     s_k = s_{k-1} + dt (tau_{k-1} + (beta_{k-1} + beta_k)/2 + r_{k-1}),  beta = (C^T q-dot - g)_a
/// (tau_{k-1}: the torque held since the last call, beta by the trapezoid rule)
///     r_k = K_O (p_k - p_0 - s_k)
/// so r follows tau_ext,a through a first-order lag of time constant 1/K_O per joint.
class MomentumObserver {
 public:
  /// gains: K_O per arm joint (1/s, > 0), model.armDofs() entries. Throws
  /// omniwbc::Error on a wrong size or a gain that is not positive and finite.
  MomentumObserver(const Model& model, Eigen::VectorXd gains);

  /// Restarts at this state: p_0 = (M q-dot)_a, r = 0. `data` holds M, C and g at
  /// (q, q-dot) (computeAllTerms and coriolisMatrix).
  Status reset(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  /// One cycle: `data` as for reset at the present (q, q-dot); tau_applied: the
  /// joint torques applied since the last call (nv entries, the arm rows are used;
  /// the measured torques where the robot has sensors, else the commanded ones).
  /// Not Ok (InvalidSize, NonFinite): the residual is set to zero and the
  /// observer restarts at the next call.
  Status update(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double dt) noexcept;

  /// The same cycle without the Coriolis matrix (what the Controller runs): with
  /// C^T q-dot = M-dot q-dot - C q-dot, the integrand is tau + M-dot q-dot - b
  /// (b = C q-dot + g, data.bias) and over one step
  ///     s_k = s_{k-1} + dt (tau_{k-1} + r_{k-1}) + (M_k - M_{k-1})_a (q-dot_k + q-dot_{k-1}) / 2
  ///           - dt (b_k + b_{k-1})_a / 2,
  /// second order in dt like update(); M and b at (q, q-dot) (b from RNEA's
  /// bias or a coriolisProduct plus g). O(n^2) multiply-adds instead of forming C
  /// (docs/collision.md).
  Status updateFromMass(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        const Eigen::Ref<const Eigen::VectorXd>& bias,
                        const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double dt) noexcept;

  /// r, one entry per arm joint (N m): the estimate of tau_ext,a.
  const Eigen::VectorXd& residual() const noexcept { return r_; }
  bool started() const noexcept { return started_; }
  /// Forget the integral: the next update() restarts at its state (no allocation).
  void restart() noexcept {
    started_ = false;
    r_.setZero();
  }

  /// The wrench [f; m] (S axes, at the frame's origin) whose arm torques
  /// J_a^T F best explain the residual: F = (J_a J_a^T + lambda^2 I)^-1 J_a r,
  /// J_a the arm columns of the frame's S-axes Jacobian (6 x nv). lambda (>= 0)
  /// damps it near singularities (lambda = 0: least squares, needs rank 6).
  Status wrenchAt(const Eigen::Ref<const Matrix6X>& J, double lambda, Vec6& F) const noexcept;

 private:
  int n_base_ = 0, n_ = 0;
  Eigen::VectorXd gains_, p0_, s_, r_, beta_, beta_now_, p_;
  Eigen::MatrixXd M_prev_;             // (M_{k-1})_a, n_ x nv (updateFromMass)
  Eigen::VectorXd qd_prev_, qd_mid_;   // nv
  Eigen::VectorXd b_prev_;             // (b_{k-1})_a
  bool started_ = false;
};

}  // namespace omniwbc
