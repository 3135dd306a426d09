#include "omniwbc/control/impedance_law.hpp"

#include <Eigen/Cholesky>

namespace omniwbc {

namespace {
/// diag(R^T, R^T) A diag(R, R): a 6x6 task-space matrix from S axes into D axes.
Mat6 intoD(const Mat3& R, const Mat6& A) {
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>() = R;
  T.bottomRightCorner<3, 3>() = R;
  return T.transpose() * A * T;
}
}  // namespace

Status impedanceTorque(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                       const Mat6& K, const Mat6& D, bool feed_forward, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  (void)model;
  if (tau.size() != ts.n) return Status::InvalidSize;
  if (!K.allFinite() || !D.allFinite() || !e.x.allFinite()) return Status::NonFinite;
  Vec6 F = -K * e.x - D * e.xd;
  if (feed_forward) F += intoD(e.R_SD, ts.Lambda) * e.vd_t + intoD(e.R_SD, ts.mu) * e.v_t;
  // J_x^T F = J_S^T diag(R, R) F
  Vec6 F_S;
  F_S << e.R_SD * F.head<3>(), e.R_SD * F.tail<3>();
  tau.noalias() = ts.J.transpose() * F_S;
  tau += data.gravity.segment(ts.offset, ts.n);
  return Status::Ok;
}

Status nullspaceTorque(const Model& model, const Data& data, const TaskSpace& ts,
                       const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& q_desired, const Eigen::Ref<const Eigen::VectorXd>& kp,
                       const Eigen::Ref<const Eigen::VectorXd>& kd, Eigen::Ref<Eigen::VectorXd> work,
                       Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const int n = ts.n, o = ts.offset;
  if (q.size() != model.nv || qd.size() != model.nv || q_desired.size() != model.nv || kp.size() != n ||
      kd.size() != n || work.size() != n || tau.size() != n)
    return Status::InvalidSize;
  for (int i = 0; i < n; ++i) {
    const int j = o + i;
    const bool base = j < model.n_base;  // eq. 3.12: only damping on the base coordinates
    work[i] = (base ? 0.0 : kp[i] * (q[j] - q_desired[j])) + kd[i] * qd[j];
  }
  if (!work.allFinite()) return Status::NonFinite;
  tau.noalias() = data.M.block(o, o, n, n) * work;  // M grad V (eq. 3.11)
  work = tau;
  tau.noalias() = -ts.N * work;
  return Status::Ok;
}

Status admittanceAcceleration(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const Eigen::Vector3d& tau_v, Eigen::Vector3d& qdd_cmd) noexcept {
  qdd_cmd.setZero();
  if (model.n_base != Model::kBaseDofs || qd.size() != model.nv) return Status::InvalidSize;
  if (!tau_v.allFinite() || !qd.allFinite()) return Status::NonFinite;
  const Eigen::Matrix3d Mb = data.M.topLeftCorner<3, 3>();  // M_v + M_a,up
  const Eigen::Vector3d rhs = tau_v - data.C.topLeftCorner<3, 3>() * qd.head<3>();
  const Eigen::LLT<Eigen::Matrix3d> llt(Mb);
  if (llt.info() != Eigen::Success) return Status::Singular;
  qdd_cmd = llt.solve(rhs);  // eq. 3.13
  return Status::Ok;
}

}  // namespace omniwbc
