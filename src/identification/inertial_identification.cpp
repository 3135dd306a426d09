#include "omniwbc/identification/inertial_identification.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"
#include "omniwbc/dynamics/spatial_kinematics.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc {

InertialParameters toParameters(const Inertia& in) {
  const Mat3 I = in.aboutOrigin();
  InertialParameters pi;
  pi << in.mass, in.mass * in.com.x(), in.mass * in.com.y(), in.mass * in.com.z(), I(0, 0), I(0, 1), I(0, 2),
      I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

Inertia fromParameters(const InertialParameters& pi) {
  Inertia in;
  in.mass = pi[0];
  in.com = pi[0] != 0 ? Vec3(pi.segment<3>(1) / pi[0]) : Vec3::Zero();
  Mat3 I;
  I << pi[4], pi[5], pi[6], pi[5], pi[7], pi[8], pi[6], pi[8], pi[9];
  in.I_com = I - in.mass * (in.com.squaredNorm() * Mat3::Identity() - in.com * in.com.transpose());
  return in;
}

Status inertialRegressor(const Model& model, Data& data, int body, const SE3& X, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 10>> Y) noexcept {
  if (body < 0 || body >= model.nv) return Status::UnknownIndex;
  if (Y.rows() != model.nv) return Status::InvalidSize;
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  if (const Status s = checkState(model, qdd); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  // Accelerations with gravity as a base acceleration (the RNEA forward pass).
  Vec6 a = Vec6::Zero();
  a.head<3>() = -model.gravity;
  for (const int j : model.support(body)) a += data.Sdot[j] * qd[j] + data.S[j] * qdd[j];
  const SE3 P = data.oMi[body] * X;
  const Vec3 r = P.p - data.ref;
  const Mat3 Rt = P.R.transpose();
  const Vec6& v = data.v[body];
  Vec6 vP, aP;  // at P's origin, in P's axes
  vP << Rt * (v.head<3>() + v.tail<3>().cross(r)), Rt * v.tail<3>();
  aP << Rt * (a.head<3>() + a.tail<3>().cross(r)), Rt * a.tail<3>();
  Y.setZero();
  for (int k = 0; k < 10; ++k) {
    SpatialInertia I;  // the k-th basis element of pi
    if (k == 0) I.m = 1;
    else if (k <= 3) I.h[k - 1] = 1;
    else {
      static constexpr int rr[6] = {0, 0, 0, 1, 1, 2}, cc[6] = {0, 1, 2, 1, 2, 2};
      I.I(rr[k - 4], cc[k - 4]) = I.I(cc[k - 4], rr[k - 4]) = 1;
    }
    const Vec6 fP = I * aP + crossForce(vP, I * vP);
    Vec6 f;  // in S axes about ref
    f.head<3>() = P.R * fP.head<3>();
    f.tail<3>() = P.R * fP.tail<3>() + r.cross(f.head<3>());
    for (const int j : model.support(body)) Y(j, k) = data.S[j].dot(f);
  }
  return Status::Ok;
}

Trajectory excitationTrajectory(const Model& model, double duration, double dt, unsigned seed, int harmonics,
                                double base_frequency) {
  if (!(duration > 0) || !(dt > 0) || harmonics < 1) throw Error("excitationTrajectory", "needs duration, dt > 0");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = model.nv;
  const double wf = 2 * M_PI * base_frequency;
  Eigen::MatrixXd A(n, harmonics), B(n, harmonics);
  Eigen::VectorXd q0(n), scale(n);
  for (int j = 0; j < n; ++j) {
    const auto& L = model.limits[j];
    const bool finite = std::isfinite(L.q_min) && std::isfinite(L.q_max);
    q0[j] = finite ? 0.5 * (L.q_min + L.q_max) : 0.0;
    // Amplitude budget: 40 % of the half range (1 rad or 1 m where unlimited).
    const double half = finite ? 0.4 * 0.5 * (L.q_max - L.q_min) : 1.0;
    for (int k = 0; k < harmonics; ++k) {
      A(j, k) = u(rng);
      B(j, k) = u(rng);
    }
    double peak = 0;
    for (int k = 0; k < harmonics; ++k) peak += (std::abs(A(j, k)) + std::abs(B(j, k))) / (wf * (k + 1));
    scale[j] = half / peak;
  }
  Trajectory tr;
  for (double t = 0; t <= duration + 1e-12; t += dt) {
    Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(n), qdd = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < harmonics; ++k) {
        const double w = wf * (k + 1), s = std::sin(w * t), c = std::cos(w * t);
        const double a = A(j, k) * scale[j], b = B(j, k) * scale[j];
        q[j] += a / w * s - b / w * c;
        qd[j] += a * c + b * s;
        qdd[j] += -a * w * s + b * w * c;
      }
    tr.t.push_back(t);
    tr.q.push_back(q);
    tr.qd.push_back(qd);
    tr.qdd.push_back(qdd);
  }
  return tr;
}

InertiaEstimate identifyInertia(const Model& model_in, InertiaTarget target, int frame,
                                const std::vector<MotionSample>& log) {
  if (log.size() < 10) throw Error("identifyInertia", "the log needs at least 10 samples");
  Model model = model_in;
  int body = 0;
  SE3 X;
  std::vector<int> cols, rows;
  InertiaEstimate est;
  if (target == InertiaTarget::Payload) {
    if (frame < 0 || frame >= static_cast<int>(model.frames.size())) throw Error("identifyInertia", "unknown frame");
    body = model.frames[frame].body;
    X = model.frames[frame].placement;
    cols = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    est.names = {"m", "m_cx", "m_cy", "m_cz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
    for (int j = 0; j < model.nv; ++j) rows.push_back(j);
  } else {
    if (model.n_base != Model::kBaseDofs) throw Error("identifyInertia", "the base needs the 3-dof base model");
    body = Model::kChassisBody;
    model.body_inertia[body] = Inertia{};  // the chassis is what we estimate
    cols = {0, 1, 2, 9};
    est.names = {"m", "m_cx", "m_cy", "Izz"};
    rows = {0, 1, 2};
  }
  const int p = static_cast<int>(cols.size()), nr = static_cast<int>(rows.size());
  Data data(model);
  Eigen::Matrix<double, Eigen::Dynamic, 10> Y(model.nv, 10);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(log.size()) * nr, p);
  Eigen::VectorXd b(A.rows());
  for (std::size_t s = 0; s < log.size(); ++s) {
    const auto& m = log[s];
    if (inertialRegressor(model, data, body, X, m.q, m.qd, m.qdd, Y) != Status::Ok ||
        rnea(model, data, m.q, m.qd, m.qdd) != Status::Ok || !m.tau.allFinite())
      throw Error("identifyInertia", cat("sample ", s, ": invalid state"));
    for (int r = 0; r < nr; ++r) {
      for (int c = 0; c < p; ++c) A(static_cast<Eigen::Index>(s) * nr + r, c) = Y(rows[r], cols[c]);
      b[static_cast<Eigen::Index>(s) * nr + r] = m.tau[rows[r]] - data.tau[rows[r]];
    }
  }
  // Column scaling for conditioning, then least squares by QR.
  const Eigen::VectorXd scale = A.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
  if (qr.rank() < p) throw Error("identifyInertia", "the motion does not excite every parameter (rank-deficient regressor)");
  const Eigen::VectorXd xs = qr.solve(b);
  est.value = xs.cwiseQuotient(scale);
  const Eigen::VectorXd res = A * est.value - b;
  const double dof = std::max(1.0, static_cast<double>(A.rows() - p));
  const double sigma2 = res.squaredNorm() / dof;
  const Eigen::MatrixXd cov = sigma2 * (As.transpose() * As).inverse();
  est.standard_error = cov.diagonal().cwiseSqrt().cwiseQuotient(scale);
  est.residual_rms = std::sqrt(res.squaredNorm() / static_cast<double>(A.rows()));
  est.samples = static_cast<int>(log.size());
  est.rows = static_cast<int>(A.rows());
  InertialParameters pi = InertialParameters::Zero();
  for (int c = 0; c < p; ++c) pi[cols[c]] = est.value[c];
  est.inertia = fromParameters(pi);
  // Physical consistency: positive mass, positive definite inertia about the COM
  // satisfying the triangle inequality (the planar base: Izz about the COM > 0).
  est.physically_consistent = est.inertia.mass > 0;
  if (!est.physically_consistent) est.consistency = "mass is not positive";
  if (est.physically_consistent && target == InertiaTarget::Payload) {
    const Eigen::SelfAdjointEigenSolver<Mat3> es(est.inertia.I_com);
    const Vec3 l = es.eigenvalues();
    if (!(l(0) > 0)) est.physically_consistent = false, est.consistency = "inertia about the COM is not positive definite";
    else if (l(0) + l(1) < l(2)) est.physically_consistent = false, est.consistency = "triangle inequality violated";
  } else if (est.physically_consistent && !(est.inertia.I_com(2, 2) > 0)) {
    est.physically_consistent = false;
    est.consistency = "Izz about the COM is not positive";
  }
  return est;
}

}  // namespace omniwbc
