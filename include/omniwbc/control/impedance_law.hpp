#pragma once
// The Cartesian impedance law with gravity compensation (section 3.3.1) and the
// null-space posture task (eqs. 3.11-3.12), as free functions on the dynamics
// terms of computeAllTerms / computeTaskSpace. Allocation-free.
#include "omniwbc/control/pose_error.hpp"
#include "omniwbc/dynamics/task_space.hpp"

namespace omniwbc {

/// tau_imp = g + J_x^T (Lambda_x v_t-dot + mu_x v_t - K x-tilde - D x-tilde-dot) over the
/// selection's coordinates, with Lambda_x, mu_x the task-space terms rotated into D.
/// Sign note: the thesis prints -Lambda v_t-dot - mu v_t; with x-tilde = x - x_d the
/// feed-forward must be added to give the closed loop of eq. 3.10 (docs/control.md).
/// mu_x is the Coriolis matrix of the D-axes task velocity J_x qd: when D turns
/// (omega_D != 0) it is diag(R^T)(mu_S + Lambda_S Omega) diag(R), Omega =
/// diag([omega_D]x, [omega_D]x); the Lambda_S Omega part is added here (it is
/// missing from eq. 3.9's law; docs/control.md derives it).
/// K and D are in D's axes. `feed_forward` = false drops the Lambda, mu terms.
/// tau has ts.n entries. Needs computeAllTerms, computeTaskSpace (mu only if with_mu).
/// mu_v_t: if given, the product mu v_t in S axes (taskCoriolisProduct of the
/// S-axes v_t), used instead of ts.mu, so that mu need not be formed.
/// Lambda_D: if given, ts.Lambda already in D axes (taskMatrixInD), not recomputed.
Status impedanceTorque(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                       const Mat6& K, const Mat6& D, bool feed_forward, Eigen::Ref<Eigen::VectorXd> tau,
                       const Vec6* mu_v_t = nullptr, const Mat6* Lambda_D = nullptr) noexcept;

/// Inertia shaping (eq. 2.61, in D axes, with the measured external wrench F_ext
/// at the task point, [force; moment] in S): F = Lambda v_t-dot + mu (J_x qd)
/// - Lambda Lambda_d^-1 (K x-tilde + D x-tilde-dot) + (Lambda Lambda_d^-1 - I) F_ext,
/// which gives Lambda_d x-tilde-ddot + D x-tilde-dot + K x-tilde = F_ext (mu with
/// D's turning, as in impedanceTorque). The
/// Coriolis term takes the whole task velocity J_x qd = x-tilde-dot + v_t, so mu
/// cancels (thesis 2.61). Lambda_d_inv in D axes. D should be designed with Lambda_d.
/// mu_v: if given, mu (J_x qd) in S axes, used instead of ts.mu.
Status impedanceTorqueShaped(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                             const Mat6& K, const Mat6& D, const Mat6& Lambda_d_inv, const Vec6& F_ext_S,
                             Eigen::Ref<Eigen::VectorXd> tau, const Vec6* mu_v = nullptr) noexcept;

/// Task-space matrix from S axes into D axes: diag(R^T, R^T) A diag(R, R).
Mat6 taskMatrixInD(const Mat3& R_SD, const Mat6& A) noexcept;

/// tau_n = -N M grad V with grad V = k_p (q - q_d) + k_d (qd - qd_d) (eqs. 3.11-3.12)
/// over the selection's coordinates. kp, kd: gains per selected coordinate. The
/// thesis' potential only damps the base (base kp = 0, qd_d = 0); a base
/// stiffness towards a moving base reference (q_d, qd_d) is the extension of
/// PostureGains::base_follows_task. The yaw difference is wrapped to (-pi, pi].
/// qd_desired: nv entries, nullptr = 0. `work` needs ts.n entries.
Status nullspaceTorque(const Model& model, const Data& data, const TaskSpace& ts,
                       const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& q_desired, const Eigen::Ref<const Eigen::VectorXd>& kp,
                       const Eigen::Ref<const Eigen::VectorXd>& kd, Eigen::Ref<Eigen::VectorXd> work,
                       Eigen::Ref<Eigen::VectorXd> tau, const Eigen::VectorXd* qd_desired = nullptr) noexcept;

}  // namespace omniwbc
