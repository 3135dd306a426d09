#include "omniwbc/estimation/momentum_observer.hpp"

#include <Eigen/Cholesky>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {

MomentumObserver::MomentumObserver(const Model& model, Eigen::VectorXd gains)
    : n_base_(model.n_base), n_(model.armDofs()), gains_(std::move(gains)) {
  if (gains_.size() != n_)
    throw Error("observer.gain", cat("has ", gains_.size(), " entries, the robot has ", n_, " arm joints"));
  for (Eigen::Index i = 0; i < gains_.size(); ++i)
    if (!std::isfinite(gains_[i]) || !(gains_[i] > 0))
      throw Error("observer.gain", cat("entry ", i, " must be positive and finite"));
  p0_ = s_ = r_ = beta_ = beta_now_ = p_ = b_prev_ = Eigen::VectorXd::Zero(n_);
  M_prev_ = Eigen::MatrixXd::Zero(n_, model.nv);
  qd_prev_ = qd_mid_ = Eigen::VectorXd::Zero(model.nv);
}

Status MomentumObserver::updateFromMass(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& bias,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double dt) noexcept {
  if (tau_applied.size() != M.cols() || qd.size() != M.cols() || bias.size() != M.rows() || M.rows() != M.cols() ||
      M_prev_.cols() != M.cols() || !(dt > 0)) {
    restart();
    return Status::InvalidSize;
  }
  const auto M_a = M.bottomRows(n_);
  const auto b_a = bias.tail(n_);
  if (!started_) {
    if (!qd.allFinite() || !M_a.allFinite() || !b_a.allFinite()) return Status::NonFinite;
    r_.setZero();
    s_.setZero();
    p0_.noalias() = M_a * qd;
    M_prev_ = M_a;
    qd_prev_ = qd;
    b_prev_ = b_a;
    started_ = true;
    return Status::Ok;
  }
  if (!tau_applied.allFinite()) {
    restart();
    return Status::NonFinite;
  }
  // The M-dot q-dot integral as (M_k - M_{k-1}) times the step's mean velocity.
  qd_mid_ = 0.5 * (qd + qd_prev_);
  M_prev_ -= M_a;  // -(M_k - M_{k-1})_a
  s_ += dt * (tau_applied.tail(n_) + r_ - 0.5 * (b_a + b_prev_));
  s_.noalias() -= M_prev_ * qd_mid_;
  M_prev_ = M_a;
  qd_prev_ = qd;
  b_prev_ = b_a;
  p_.noalias() = M_a * qd;
  r_ = gains_.cwiseProduct(p_ - p0_ - s_);
  if (!r_.allFinite()) {
    restart();
    return Status::NonFinite;
  }
  return Status::Ok;
}

Status MomentumObserver::reset(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  started_ = false;
  r_.setZero();
  s_.setZero();
  if (qd.size() != data.M.cols() || data.C.rows() != data.M.rows()) return Status::InvalidSize;
  p0_.noalias() = data.M.bottomRows(n_) * qd;  // (M qd)_a
  beta_.noalias() = data.C.rightCols(n_).transpose() * qd;  // (C^T qd)_a
  beta_ -= data.gravity.tail(n_);
  if (!p0_.allFinite() || !beta_.allFinite()) return Status::NonFinite;
  started_ = true;
  return Status::Ok;
}

Status MomentumObserver::update(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double dt) noexcept {
  if (tau_applied.size() != data.M.cols() || !(dt > 0)) {
    restart();
    return Status::InvalidSize;
  }
  if (!started_) return reset(data, qd);
  if (!tau_applied.allFinite()) {
    restart();
    return Status::NonFinite;
  }
  // s_k = s_{k-1} + dt (tau_{k-1} + (beta_{k-1} + beta_k) / 2 + r_{k-1}): the
  // torque is held over the step (exact), beta by the trapezoid rule.
  beta_now_.noalias() = data.C.rightCols(n_).transpose() * qd;
  beta_now_ -= data.gravity.tail(n_);
  s_ += dt * (tau_applied.tail(n_) + 0.5 * (beta_ + beta_now_) + r_);
  beta_ = beta_now_;
  p_.noalias() = data.M.bottomRows(n_) * qd;
  r_ = gains_.cwiseProduct(p_ - p0_ - s_);
  if (!r_.allFinite() || !beta_.allFinite()) {
    restart();
    return Status::NonFinite;
  }
  return Status::Ok;
}

Status MomentumObserver::wrenchAt(const Eigen::Ref<const Matrix6X>& J, double lambda, Vec6& F) const noexcept {
  F.setZero();
  if (J.cols() != n_base_ + n_) return Status::InvalidSize;
  if (!(lambda >= 0) || !std::isfinite(lambda)) return Status::NonFinite;
  const auto Ja = J.rightCols(n_);
  Mat6 A;
  A.noalias() = Ja * Ja.transpose();
  A.diagonal().array() += lambda * lambda;
  Vec6 b;
  b.noalias() = Ja * r_;
  const Eigen::LDLT<Mat6> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * std::max(1.0, A.diagonal().maxCoeff())))
    return Status::Singular;
  F = ldlt.solve(b);
  return F.allFinite() ? Status::Ok : Status::NonFinite;
}

}  // namespace omniwbc
