#include "omniwbc/dynamics/task_space.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "small_cholesky.hpp"

namespace omniwbc {

TaskSpace::TaskSpace(const Model& model, Bodies b)
    : bodies(b), offset(selectionOffset(model, b)), n(selectionSize(model, b)), J(Matrix6X::Zero(6, n)),
      Jdot(Matrix6X::Zero(6, n)), Msel(Eigen::MatrixXd::Zero(n, n)), inv_diag(Eigen::VectorXd::Zero(n)),
      JMinv(Matrix6X::Zero(6, n)),
      Jbar(Eigen::MatrixXd::Zero(n, 6)), N(Eigen::MatrixXd::Zero(n, n)), CJbar(Eigen::MatrixXd::Zero(n, 6)),
      x(Eigen::VectorXd::Zero(n)), y(Eigen::VectorXd::Zero(n)), y_full(Eigen::VectorXd::Zero(model.nv)),
      Cy_full(Eigen::VectorXd::Zero(model.nv)) {}

namespace {
/// M_sel = L L^T into ts.Msel (lower triangle) and ts.inv_diag, at compile-time size N.
template <int N>
Status factorSelectionAt(const Data& data, TaskSpace& ts) {
  Eigen::Map<Eigen::Matrix<double, N, N>> A(ts.Msel.data(), ts.n, ts.n);
  A = data.M.block(ts.offset, ts.offset, ts.n, ts.n);
  return detail::choleskyInPlace<N>(A, ts.n, ts.inv_diag.data()) ? Status::Ok : Status::Singular;
}

Status factorSelection(const Model& model, const Data& data, TaskSpace& ts) {
  if (ts.n != selectionSize(model, ts.bodies) || ts.n == 0) return Status::InvalidSize;
  return detail::withSmallSize(ts.n, [&]<int N>() { return factorSelectionAt<N>(data, ts); });
}

/// The n-dependent part of computeTaskSpace with the size known at compile
/// time (N = Eigen::Dynamic for any other size): at n = 10 the fixed-size loops
/// unroll and vectorise, about twice as fast as the dynamic ones (measured).
///   M_sel = L L^T (factorSelectionAt),
///   ts.JMinv = J M^-1: J L^-T by forward substitution over its columns, then
///   (J L^-T) L^-1 backward (each column a contiguous 6-vector),
///   Lambda^-1 = (J M^-1) J^T.
template <int N>
Status factorAndProject(const Data& data, TaskSpace& ts) {
  if (const Status s = factorSelectionAt<N>(data, ts); s != Status::Ok) return s;
  const int n = N == Eigen::Dynamic ? ts.n : N;
  const Eigen::Map<const Eigen::Matrix<double, N, N>> A(ts.Msel.data(), n, n);
  const double* inv = ts.inv_diag.data();
  Eigen::Map<const Eigen::Matrix<double, 6, N>> J(ts.J.data(), 6, n);
  Eigen::Map<Eigen::Matrix<double, 6, N>> W(ts.JMinv.data(), 6, n);
  W = J;
  // Column i is copied out before it updates the others: through the maps the
  // compiler cannot tell that it is not among them (docs/dynamics.md, task space).
  for (int i = 0; i < n; ++i) {  // W <- W L^-T
    const Vec6 wi = W.col(i) * inv[i];
    W.col(i) = wi;
    for (int k = i + 1; k < n; ++k) W.col(k) -= A(k, i) * wi;
  }
  for (int i = n - 1; i >= 0; --i) {  // W <- W L^-1
    const Vec6 wi = W.col(i) * inv[i];
    W.col(i) = wi;
    for (int k = 0; k < i; ++k) W.col(k) -= A(i, k) * wi;
  }
  ts.Lambda_inv.noalias() = W.lazyProduct(J.transpose());
  return Status::Ok;
}

/// J-bar = M^-1 J^T Lambda = (J M^-1)^T Lambda (eq. 2.53b), at compile-time size N.
template <int N>
void dynamicallyConsistentInverse(TaskSpace& ts) {
  const int n = N == Eigen::Dynamic ? ts.n : N;
  Eigen::Map<const Eigen::Matrix<double, 6, N>> W(ts.JMinv.data(), 6, n);
  Eigen::Map<Eigen::Matrix<double, N, 6>> Jbar(ts.Jbar.data(), n, 6);
  Jbar.noalias() = W.transpose().lazyProduct(ts.Lambda);
}

/// J-dot of the selected columns for a point (in S) on a body, from the spatial
/// velocities of computeAllTerms: column j = [Sd_lin + Sd_ang x r + S_ang x v_p; Sd_ang].
void selectedJacobianDerivative(const Model& model, const Data& data, int body, const Vec3& p, TaskSpace& ts) {
  const Vec3 r = p - data.ref;
  const Vec6& v = data.v[body];
  const Vec3 vp = v.head<3>() + v.tail<3>().cross(r);
  ts.Jdot.setZero();
  for (const int j : model.support(body)) {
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
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    zeroOutputs(ts);
    return Status::UnknownIndex;
  }
  if (const Status s = frameJacobian(model, data, frame, data.J); s != Status::Ok) return s;
  return computeTaskSpace(model, data, frame, data.J, ts, opt);
}

Status computeTaskSpace(const Model& model, Data& data, int frame, const Eigen::Ref<const Matrix6X>& J,
                        TaskSpace& ts, const TaskSpaceOptions& opt) noexcept {
  ts.has_N = false;
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    zeroOutputs(ts);
    return Status::UnknownIndex;
  }
  if (J.cols() != model.nv || ts.n != selectionSize(model, ts.bodies) || ts.n == 0) {
    zeroOutputs(ts);
    return Status::InvalidSize;
  }
  if (!J.allFinite()) {
    zeroOutputs(ts);
    return Status::NonFinite;
  }
  ts.J = J.middleCols(ts.offset, ts.n);
  const Status factored =
      detail::withSmallSize(ts.n, [&]<int N>() { return factorAndProject<N>(data, ts); });
  if (factored != Status::Ok) {
    zeroOutputs(ts);
    return factored;
  }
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
    // Lambda = (L L^T)^-1 = L^-T L^-1, the 6 x 6 triangular inverse by hand:
    // Eigen's triangular solve of a matrix goes through its blocked GEMM path,
    // which costs more than the arithmetic at this size.
    const Mat6 L = chol.matrixL();
    Mat6 Li = Mat6::Zero();
    for (int j = 0; j < 6; ++j) {
      Li(j, j) = 1.0 / L(j, j);
      for (int i = j + 1; i < 6; ++i) {
        double sum = 0;
        for (int k = j; k < i; ++k) sum -= L(i, k) * Li(k, j);
        Li(i, j) = sum / L(i, i);
      }
    }
    ts.Lambda.noalias() = Li.transpose() * Li;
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
  detail::withSmallSize(ts.n, [&]<int N>() { dynamicallyConsistentInverse<N>(ts); });  // eq. 2.53b
  if (opt.with_nullspace) {
    ts.N.setIdentity();
    ts.N.noalias() -= ts.J.transpose().lazyProduct(ts.Jbar.transpose());  // eq. 2.81
    ts.has_N = true;
  }
  if (opt.with_mu || opt.with_jdot) {
    const Frame& f = model.frames[frame];
    selectedJacobianDerivative(model, data, f.body, data.oMi[f.body].act(f.placement.p), ts);
  }
  if (opt.with_mu) {
    // mu = J-bar^T C J-bar - Lambda J-dot J-bar (eq. 2.53c with J-bar^T M J-bar = Lambda).
    ts.CJbar.noalias() = data.C.block(ts.offset, ts.offset, ts.n, ts.n).lazyProduct(ts.Jbar);
    ts.mu.noalias() = ts.Jbar.transpose().lazyProduct(ts.CJbar);
    const Mat6 JdJbar = ts.Jdot.lazyProduct(ts.Jbar);
    ts.mu.noalias() -= ts.Lambda * JdJbar;
  }
  return Status::Ok;
}

namespace {
Status taskCoriolis(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, Vec6& out, const VecRef* y2,
                    Eigen::Ref<Eigen::VectorXd>* out2, const VecRef* y0 = nullptr, const VecRef* y3 = nullptr,
                    Eigen::Ref<Eigen::VectorXd>* out3 = nullptr) {
  out.setZero();
  if (!v.allFinite()) return Status::NonFinite;
  if (ts.y_full.size() != model.nv) return Status::InvalidSize;
  if (y0 && (y0->size() != ts.n || !y0->allFinite())) return y0->size() != ts.n ? Status::InvalidSize : Status::NonFinite;
  ts.x.noalias() = ts.Jbar * v;  // J-bar v
  if (y0) ts.x += *y0;           // and a joint-space velocity of the selection
  ts.y_full.setZero();
  ts.y_full.segment(ts.offset, ts.n) = ts.x;
  const Status s = y2 && y3 ? coriolisProduct3(model, data, ts.y_full, *y2, *y3, ts.Cy_full, *out2, *out3)
                   : y2     ? coriolisProduct2(model, data, ts.y_full, *y2, ts.Cy_full, *out2)
                   : y3     ? coriolisProduct2(model, data, ts.y_full, *y3, ts.Cy_full, *out3)
                            : coriolisProduct(model, data, ts.y_full, ts.Cy_full);
  if (s != Status::Ok) return s;
  out.noalias() = ts.Jbar.transpose() * ts.Cy_full.segment(ts.offset, ts.n);
  const Vec6 jd = ts.Jdot * ts.x;
  out.noalias() -= ts.Lambda * jd;
  return Status::Ok;
}
}  // namespace

Status taskCoriolisProduct(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, Vec6& out) noexcept {
  return taskCoriolis(model, data, ts, v, out, nullptr, nullptr);
}

Status taskCoriolisProduct(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, Vec6& out,
                           const VecRef& y2, Eigen::Ref<Eigen::VectorXd> out2) noexcept {
  return taskCoriolis(model, data, ts, v, out, &y2, &out2);
}

Status taskCoriolisProductWith(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, const VecRef& y0,
                               Vec6& out, const VecRef* y2, Eigen::Ref<Eigen::VectorXd>* out2, const VecRef* y3,
                               Eigen::Ref<Eigen::VectorXd>* out3) noexcept {
  if ((y2 == nullptr) != (out2 == nullptr) || (y3 == nullptr) != (out3 == nullptr)) return Status::InvalidSize;
  return taskCoriolis(model, data, ts, v, out, y2, out2, &y0, y3, out3);
}

Status nullspaceProject(const TaskSpace& ts, const Eigen::Ref<const Eigen::VectorXd>& w,
                        Eigen::Ref<Eigen::VectorXd> out) noexcept {
  if (w.size() != ts.n || out.size() != ts.n) return Status::InvalidSize;
  const Vec6 f = ts.Jbar.transpose() * w;
  out = w;
  out.noalias() -= ts.J.transpose() * f;  // eq. 2.81
  return Status::Ok;
}

Status factorSelectionInertia(const Model& model, const Data& data, TaskSpace& ts) noexcept {
  return factorSelection(model, data, ts);
}

Status reflectedMassFactored(TaskSpace& ws, const Eigen::Ref<const Matrix6X>& J_point, const Vec3& u,
                             double& mass) noexcept {
  mass = 0.0;
  if (!u.allFinite()) return Status::NonFinite;
  const double norm = u.norm();
  if (!(norm > 1e-12)) return Status::InvalidSize;
  // u^T J_tr M^-1 J_tr^T u with x = J_tr^T u.
  ws.x.noalias() = J_point.block(0, ws.offset, 3, ws.n).transpose() * (u / norm);
  ws.y = ws.x;
  detail::withSmallSize(ws.n, [&]<int N>() {
    const Eigen::Map<const Eigen::Matrix<double, N, N>> L(ws.Msel.data(), ws.n, ws.n);
    detail::choleskySolveInPlace<N>(L, ws.inv_diag.data(), ws.y.data(), ws.n);
  });
  const double inv = ws.x.dot(ws.y);
  if (!(inv > 1e-15)) return Status::Singular;
  mass = 1.0 / inv;  // eq. 2.83
  return Status::Ok;
}

Status reflectedMass(const Model& model, Data& data, int body, const Vec3& point, const Vec3& u,
                     TaskSpace& ws, double& mass) noexcept {
  mass = 0.0;
  if (!u.allFinite() || !point.allFinite()) return Status::NonFinite;
  if (!(u.norm() > 1e-12)) return Status::InvalidSize;
  if (const Status s = pointJacobian(model, data, body, point, data.J); s != Status::Ok) return s;
  if (const Status s = factorSelection(model, data, ws); s != Status::Ok) return s;
  return reflectedMassFactored(ws, data.J, u, mass);
}

}  // namespace omniwbc
