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
/// K and D are in D's axes. `feed_forward` = false drops the Lambda, mu terms.
/// tau has ts.n entries. Needs computeAllTerms, computeTaskSpace (mu only if with_mu).
Status impedanceTorque(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                       const Mat6& K, const Mat6& D, bool feed_forward, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

/// tau_n = -N M grad V with grad V = [k_v qd_v; k_p (q_a - q_a,d) + k_d qd_a] (eqs. 3.11-3.12)
/// over the selection's coordinates. kp, kd: gains per selected coordinate (the
/// base entries of kp are ignored: the potential only damps the base).
/// `work` needs ts.n entries.
Status nullspaceTorque(const Model& model, const Data& data, const TaskSpace& ts,
                       const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& q_desired, const Eigen::Ref<const Eigen::VectorXd>& kp,
                       const Eigen::Ref<const Eigen::VectorXd>& kd, Eigen::Ref<Eigen::VectorXd> work,
                       Eigen::Ref<Eigen::VectorXd> tau) noexcept;

/// Admittance interface, first stage (eq. 3.13): the base acceleration that the
/// base torques tau_v (3 entries) would produce in free motion,
/// qdd_v,cmd = (M_v + M_a,up)^-1 (tau_v - C_v qd_v), with the base block of
/// data.C (coriolisMatrix). Needs crba/computeAllTerms and coriolisMatrix.
Status admittanceAcceleration(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const Eigen::Vector3d& tau_v, Eigen::Vector3d& qdd_cmd) noexcept;

}  // namespace omniwbc
