#include "omniwbc/control/impedance_law.hpp"

#include <cmath>

namespace omniwbc {

Mat6 taskMatrixInD(const Mat3& R, const Mat6& A) noexcept {
  Mat6 out;
  const Mat3 Rt = R.transpose();
  out.topLeftCorner<3, 3>().noalias() = Rt * A.topLeftCorner<3, 3>() * R;
  out.topRightCorner<3, 3>().noalias() = Rt * A.topRightCorner<3, 3>() * R;
  out.bottomLeftCorner<3, 3>().noalias() = Rt * A.bottomLeftCorner<3, 3>() * R;
  out.bottomRightCorner<3, 3>().noalias() = Rt * A.bottomRightCorner<3, 3>() * R;
  return out;
}

namespace {
/// A task vector from S axes into D axes.
Vec6 toD(const Mat3& R, const Vec6& v) {
  Vec6 out;
  out << R.transpose() * v.head<3>(), R.transpose() * v.tail<3>();
  return out;
}

/// Omega y = [w x y_lin; w x y_ang] for a task vector y in D axes, w = ^D omega_D
/// (the tail of v_t, eq. 3.8): with y = J_x qd, d/dt diag(R, R) y = diag(R, R)
/// (y-dot + Omega y), so mu_x = diag(R^T) (mu_S + Lambda_S Omega_S) diag(R)
/// (docs/control.md, "The feed-forward when D turns").
Vec6 turningTerm(const Vec3& w, const Vec6& y) {
  Vec6 out;
  out << w.cross(y.head<3>()), w.cross(y.tail<3>());
  return out;
}

/// tau = J_x^T F + g over the selection: J_x^T F = J_S^T diag(R, R) F.
void applyTaskForce(const Data& data, const TaskSpace& ts, const Mat3& R, const Vec6& F,
                    Eigen::Ref<Eigen::VectorXd> tau) {
  Vec6 F_S;
  F_S << R * F.head<3>(), R * F.tail<3>();
  tau.noalias() = ts.J.transpose() * F_S;
  tau += data.gravity.segment(ts.offset, ts.n);
}
}  // namespace

Status impedanceTorque(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                       const Mat6& K, const Mat6& D, bool feed_forward, Eigen::Ref<Eigen::VectorXd> tau,
                       const Vec6* mu_v_t, const Mat6* Lambda_D) noexcept {
  (void)model;
  if (tau.size() != ts.n) return Status::InvalidSize;
  if (!K.allFinite() || !D.allFinite() || !e.x.allFinite()) return Status::NonFinite;
  Vec6 F = -K * e.x - D * e.xd;
  if (feed_forward) {
    // Lambda_x v_t-dot + mu_x v_t, mu_x with D's turning (turningTerm).
    const Vec6 vd = e.vd_t + turningTerm(e.v_t.tail<3>(), e.v_t);
    F += (Lambda_D ? *Lambda_D : taskMatrixInD(e.R_SD, ts.Lambda)) * vd;
    F += mu_v_t ? toD(e.R_SD, *mu_v_t) : Vec6(taskMatrixInD(e.R_SD, ts.mu) * e.v_t);
  }
  applyTaskForce(data, ts, e.R_SD, F, tau);
  return Status::Ok;
}

Status impedanceTorqueShaped(const Model& model, const Data& data, const TaskSpace& ts, const PoseError& e,
                             const Mat6& K, const Mat6& D, const Mat6& Lambda_d_inv, const Vec6& F_ext_S,
                             Eigen::Ref<Eigen::VectorXd> tau, const Vec6* mu_v) noexcept {
  (void)model;
  if (tau.size() != ts.n) return Status::InvalidSize;
  if (!K.allFinite() || !D.allFinite() || !Lambda_d_inv.allFinite() || !F_ext_S.allFinite() || !e.x.allFinite())
    return Status::NonFinite;
  const Mat3 Rt = e.R_SD.transpose();
  Vec6 F_ext;
  F_ext << Rt * F_ext_S.head<3>(), Rt * F_ext_S.tail<3>();
  const Mat6 L = taskMatrixInD(e.R_SD, ts.Lambda);
  const Mat6 LLdi = L * Lambda_d_inv;
  // eq. 2.61, mu_x y with D's turning (turningTerm), y = J_x qd = x-tilde-dot + v_t.
  Vec6 F = L * (e.vd_t + turningTerm(e.v_t.tail<3>(), e.xd + e.v_t));
  F += mu_v ? toD(e.R_SD, *mu_v) : Vec6(taskMatrixInD(e.R_SD, ts.mu) * (e.xd + e.v_t));
  F.noalias() -= LLdi * (K * e.x + D * e.xd);
  F.noalias() += LLdi * F_ext - F_ext;
  applyTaskForce(data, ts, e.R_SD, F, tau);
  return Status::Ok;
}

Status nullspaceTorque(const Model& model, const Data& data, const TaskSpace& ts,
                       const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& q_desired, const Eigen::Ref<const Eigen::VectorXd>& kp,
                       const Eigen::Ref<const Eigen::VectorXd>& kd, Eigen::Ref<Eigen::VectorXd> work,
                       Eigen::Ref<Eigen::VectorXd> tau, const Eigen::VectorXd* qd_desired) noexcept {
  const int n = ts.n, o = ts.offset;
  if (qd_desired && qd_desired->size() != model.nv) return Status::InvalidSize;
  if (q.size() != model.nv || qd.size() != model.nv || q_desired.size() != model.nv || kp.size() != n ||
      kd.size() != n || work.size() != n || tau.size() != n)
    return Status::InvalidSize;
  for (int i = 0; i < n; ++i) {
    const int j = o + i;
    double dq = q[j] - q_desired[j];
    if (model.n_base > 0 && j == 2) dq = std::remainder(dq, 2.0 * M_PI);  // the base yaw
    const double dqd = qd[j] - (qd_desired ? (*qd_desired)[j] : 0.0);
    work[i] = kp[i] * dq + kd[i] * dqd;
  }
  if (!work.allFinite()) return Status::NonFinite;
  tau.noalias() = data.M.block(o, o, n, n) * work;  // M grad V (eq. 3.11)
  work = tau;
  if (ts.has_N) {
    tau.noalias() = -ts.N * work;
  } else {
    if (const Status s = nullspaceProject(ts, work, tau); s != Status::Ok) return s;
    tau = -tau;
  }
  return Status::Ok;
}

}  // namespace omniwbc
