#include "omniwbc/dynamics/task_space.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "omniwbc/kinematics/jacobian.hpp"

namespace omniwbc {

TaskSpace::TaskSpace(const Model& model, Bodies b)
    : bodies(b), offset(selectionOffset(model, b)), n(selectionSize(model, b)), J(Matrix6X::Zero(6, n)),
      Jdot(Matrix6X::Zero(6, n)), Msel(Eigen::MatrixXd::Zero(n, n)), llt(n), MinvJt(Eigen::MatrixXd::Zero(n, 6)),
      Jbar(Eigen::MatrixXd::Zero(n, 6)), N(Eigen::MatrixXd::Zero(n, n)), CJbar(Eigen::MatrixXd::Zero(n, 6)),
      x(Eigen::VectorXd::Zero(n)), y(Eigen::VectorXd::Zero(n)) {}

namespace {
Status factorSelection(const Model& model, const Data& data, TaskSpace& ts) {
  if (ts.n != selectionSize(model, ts.bodies) || ts.n == 0) return Status::InvalidSize;
  ts.Msel = data.M.block(ts.offset, ts.offset, ts.n, ts.n);
  ts.llt.compute(ts.Msel);
  return ts.llt.info() == Eigen::Success ? Status::Ok : Status::Singular;
}

/// J-dot of the selected columns for a point (in S) on a body, from the spatial
/// velocities of computeAllTerms: column j = [Sd_lin + Sd_ang x r + S_ang x v_p; Sd_ang].
void selectedJacobianDerivative(const Model& model, const Data& data, int body, const Vec3& p, TaskSpace& ts) {
  const Vec3 r = p - data.ref;
  const Vec6& v = data.v[body];
  const Vec3 vp = v.head<3>() + v.tail<3>().cross(r);
  ts.Jdot.setZero();
  for (const int j : model.support[body]) {
    if (j < ts.offset || j >= ts.offset + ts.n) continue;
    const Vec6& S = data.S[j];
    const Vec6& Sd = data.Sdot[j];
    auto col = ts.Jdot.col(j - ts.offset);
    col.head<3>() = Sd.head<3>() + Sd.tail<3>().cross(r) + S.tail<3>().cross(vp);
    col.tail<3>() = Sd.tail<3>();
  }
}

void zeroOutputs(TaskSpace& ts) {
  ts.Lambda.setZero();
  ts.mu.setZero();
  ts.Jbar.setZero();
  ts.N.setIdentity();
  ts.condition = std::numeric_limits<double>::infinity();
}
}  // namespace

Status computeTaskSpace(const Model& model, Data& data, int frame, TaskSpace& ts,
                        const TaskSpaceOptions& opt) noexcept {
  if (const Status s = frameJacobian(model, data, frame, data.J); s != Status::Ok) return s;
  if (const Status s = factorSelection(model, data, ts); s != Status::Ok) {
    zeroOutputs(ts);
    return s;
  }
  ts.J = data.J.middleCols(ts.offset, ts.n);
  ts.MinvJt = ts.J.transpose();
  ts.llt.solveInPlace(ts.MinvJt);
  // Small products: coefficient-based (lazyProduct) beats the blocked GEMM path here.
  ts.Lambda_inv.noalias() = ts.J.lazyProduct(ts.MinvJt);
  ts.regularised = false;
  // Fast path: a Cholesky factor of Lambda^-1. In robust mode it is taken only
  // when Lambda^-1 - threshold I is positive definite (every eigenvalue above
  // the threshold, so no damping applies); otherwise the eigen-decomposition.
  const Eigen::LLT<Mat6> chol(ts.Lambda_inv);
  bool fast = chol.info() == Eigen::Success;
  if (fast && opt.damping > 0)
    fast = Eigen::LLT<Mat6>(ts.Lambda_inv - opt.threshold * Mat6::Identity()).info() == Eigen::Success;
  if (fast) {
    const Vec6 pivots = chol.matrixLLT().diagonal().cwiseAbs2();
    // Pivot ratio: an estimate of the condition number; min pivot bounds the smallest eigenvalue from above.
    ts.min_eigenvalue = pivots.minCoeff();
    ts.condition = pivots.maxCoeff() / ts.min_eigenvalue;
    if (ts.min_eigenvalue <= 1e-12 * pivots.maxCoeff()) fast = false;
  }
  if (fast) {
    ts.Lambda.setIdentity();
    chol.solveInPlace(ts.Lambda);
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat6> es(ts.Lambda_inv);
    const Vec6 e = es.eigenvalues();
    ts.min_eigenvalue = e(0);
    ts.condition = e(0) > 0 ? e(5) / e(0) : std::numeric_limits<double>::infinity();
    Vec6 inv_e;
    for (int i = 0; i < 6; ++i) {
      if (opt.damping > 0 && e(i) < opt.threshold) {
        const double x = std::max(0.0, e(i)) / opt.threshold;
        const double rho2 = opt.damping * opt.damping * (1.0 - x * x);
        inv_e(i) = std::max(0.0, e(i)) / (e(i) * e(i) + rho2);
        ts.regularised = true;
      } else if (e(i) > 1e-12 * std::max(1.0, e(5))) {
        inv_e(i) = 1.0 / e(i);
      } else {
        zeroOutputs(ts);
        return Status::Singular;
      }
    }
    ts.Lambda.noalias() = es.eigenvectors() * inv_e.asDiagonal() * es.eigenvectors().transpose();
  }
  ts.Jbar.noalias() = ts.MinvJt.lazyProduct(ts.Lambda);  // eq. 2.53b
  ts.N.setIdentity();
  ts.N.noalias() -= ts.J.transpose().lazyProduct(ts.Jbar.transpose());  // eq. 2.81
  if (opt.with_mu) {
    const Frame& f = model.frames[frame];
    selectedJacobianDerivative(model, data, f.body, data.oMi[f.body].act(f.placement.p), ts);
    // mu = J-bar^T C J-bar - Lambda J-dot J-bar (eq. 2.53c with J-bar^T M J-bar = Lambda).
    ts.CJbar.noalias() = data.C.block(ts.offset, ts.offset, ts.n, ts.n).lazyProduct(ts.Jbar);
    ts.mu.noalias() = ts.Jbar.transpose().lazyProduct(ts.CJbar);
    const Mat6 JdJbar = ts.Jdot.lazyProduct(ts.Jbar);
    ts.mu.noalias() -= ts.Lambda * JdJbar;
  }
  return Status::Ok;
}

Status reflectedMass(const Model& model, Data& data, int body, const Vec3& point, const Vec3& u,
                     TaskSpace& ws, double& mass) noexcept {
  mass = 0.0;
  if (!u.allFinite() || !point.allFinite()) return Status::NonFinite;
  const double norm = u.norm();
  if (!(norm > 1e-12)) return Status::InvalidSize;
  if (const Status s = pointJacobian(model, data, body, point, data.J); s != Status::Ok) return s;
  if (const Status s = factorSelection(model, data, ws); s != Status::Ok) return s;
  // u^T J_tr M^-1 J_tr^T u with x = J_tr^T u.
  ws.x.noalias() = data.J.block(0, ws.offset, 3, ws.n).transpose() * (u / norm);
  ws.y = ws.x;
  ws.llt.solveInPlace(ws.y);
  const double inv = ws.x.dot(ws.y);
  if (!(inv > 1e-15)) return Status::Singular;
  mass = 1.0 / inv;  // eq. 2.83
  return Status::Ok;
}

}  // namespace omniwbc
