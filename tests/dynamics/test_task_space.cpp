// Task-space dynamics (eq. 2.53), null-space projection (2.81), reflected mass
// (2.83) and the sub-body blocks of eq. 2.47, against dense linear algebra and
// the forward dynamics.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <Eigen/Eigenvalues>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

/// Exact condition number of Lambda^-1 (the library may report an estimate).
double exactCondition(const TaskSpace& ts) {
  const Eigen::SelfAdjointEigenSolver<Mat6> es(ts.Lambda_inv);
  return es.eigenvalues()(0) > 0 ? es.eigenvalues()(5) / es.eigenvalues()(0) : 1e300;
}

TEST(TaskSpace, MatchesTheDefinitionsForEverySelection) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(1);
    for (Bodies b : {Bodies::Whole, Bodies::Arm}) {
      TaskSpace ts(m, b);
      int checked = 0;
      for (int s = 0; s < 50; ++s) {
        const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
        EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
        EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
        const Status st = computeTaskSpace(m, d, m.tool_frame, ts);
        // Near-singular samples (a 5- or 6-dof arm alone often is) lose digits in
        // any implementation: they are checked by the robust-mode test instead.
        if (st == Status::Singular || exactCondition(ts) > 1e7) continue;
        ASSERT_EQ(st, Status::Ok);
        ++checked;
        const int o = ts.offset, n = ts.n;
        const Eigen::MatrixXd Minv = d.M.block(o, o, n, n).inverse();
        Matrix6X J(6, m.nv), Jd(6, m.nv);
        EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);  // the classical velocities for the reference J-dot
        EXPECT_EQ(frameJacobian(m, d, m.tool_frame, J), Status::Ok);
        const Frame& f = m.frames[m.tool_frame];
        EXPECT_EQ(pointJacobianDerivative(m, d, f.body, f.placement.p, Jd), Status::Ok);
        const Eigen::MatrixXd Js = J.middleCols(o, n), Jds = Jd.middleCols(o, n);
        const Mat6 Lambda = (Js * Minv * Js.transpose()).inverse();
        const double scale = Lambda.norm();
        EXPECT_LT((ts.Lambda - Lambda).norm(), 1e-8 * scale) << label << " cond " << ts.condition;
        const Eigen::MatrixXd Jbar = Minv * Js.transpose() * Lambda;
        EXPECT_LT((ts.Jbar - Jbar).norm(), 1e-8 * std::max(1.0, Jbar.norm())) << label;
        EXPECT_LT((Js * ts.Jbar - Mat6::Identity()).norm(), 1e-8) << label;
        // mu = Lambda (J M^-1 C - J-dot) J-bar, the textbook form of eq. 2.53c.
        const Mat6 mu = Lambda * (Js * Minv * d.C.block(o, o, n, n) - Jds) * Jbar;
        EXPECT_LT((ts.mu - mu).norm(), 1e-7 * std::max(1.0, mu.norm())) << label;
        EXPECT_TRUE(std::isfinite(ts.condition));
      }
      if (b == Bodies::Whole) EXPECT_GE(checked, 40) << label;
    }
  }
}

// Footnote 15: F = J-bar^T N tau_0 = 0; and the forward dynamics agree: a null-space
// torque on top of the bias adds no end-effector acceleration: J M^-1 N tau_0 = 0.
TEST(TaskSpace, NullSpaceTorquesGiveNoEndEffectorForceOrAcceleration) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    TaskSpace ts(m, Bodies::Whole);
    std::mt19937 rng(2);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    int checked = 0;
    for (int s = 0; s < 100; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      const Eigen::VectorXd tau0 = test::randomVelocity(m, rng, 50.0);
      EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      ASSERT_EQ(computeTaskSpace(m, d, m.tool_frame, ts, {0.0, 1e-3, false}), Status::Ok);
      if (exactCondition(ts) > 1e6) continue;  // digits lost ~ condition x 1e-16
      ++checked;
      const Eigen::VectorXd tau_n = ts.N * tau0;
      EXPECT_LT((ts.Jbar.transpose() * tau_n).norm(), 1e-9 * tau0.norm()) << label << " cond " << ts.condition;
      // The product form N w without N, and the task space without forming N.
      Eigen::VectorXd projected(ts.n);
      ASSERT_EQ(nullspaceProject(ts, tau0, projected), Status::Ok);
      EXPECT_LT((projected - tau_n).norm(), 1e-12 * std::max(1.0, tau0.norm()));
      TaskSpace lean(m, Bodies::Whole);
      TaskSpaceOptions lean_opt{0.0, 1e-3, false};
      lean_opt.with_nullspace = false;
      // computeTaskSpace above left the tool Jacobian in d.J: pass it.
      ASSERT_EQ(computeTaskSpace(m, d, m.tool_frame, d.J, lean, lean_opt), Status::Ok);
      EXPECT_FALSE(lean.has_N);
      EXPECT_LT((lean.Lambda - ts.Lambda).norm(), 1e-12 * ts.Lambda.norm());
      const Eigen::VectorXd tau = d.bias + tau_n;
      EXPECT_EQ(forwardDynamics(m, d, q, qd, tau, zero), Status::Ok);
      EXPECT_LT((ts.J * d.qdd).norm(), 1e-7 * std::max(1.0, d.qdd.norm())) << label;
    }
    EXPECT_GE(checked, 80) << label;
  }
}

TEST(TaskSpace, RobustModeStaysFiniteAtASingularity) {
  const Model m = test::allTestRobots().front().model;  // Panda
  Data d(m);
  TaskSpace ts(m, Bodies::Arm);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);  // arm stretched upright: singular
  EXPECT_EQ(computeAllTerms(m, d, q, q, m.flange_frame), Status::Ok);
  EXPECT_EQ(computeTaskSpace(m, d, m.flange_frame, ts, {0.0, 1e-3, false}), Status::Singular);
  EXPECT_TRUE(ts.Lambda.isZero(0.0));
  EXPECT_FALSE(std::isfinite(ts.condition));
  ASSERT_EQ(computeTaskSpace(m, d, m.flange_frame, ts, {0.05, 1e-2, false}), Status::Ok);
  EXPECT_TRUE(ts.regularised);
  EXPECT_TRUE(ts.Lambda.allFinite());
  EXPECT_TRUE(ts.N.allFinite());
  EXPECT_LT(ts.Lambda.norm(), 1e4);
  EXPECT_LT(ts.min_eigenvalue, 1e-9);
  // Away from the singularity the robust mode changes nothing.
  q.tail<7>() << 0, -0.5, 0, -2.0, 0, 1.6, 0.8;
  EXPECT_EQ(computeAllTerms(m, d, q, q, m.flange_frame), Status::Ok);
  TaskSpace plain(m, Bodies::Arm);
  EXPECT_EQ(computeTaskSpace(m, d, m.flange_frame, plain, {0.0, 1e-3, false}), Status::Ok);
  EXPECT_EQ(computeTaskSpace(m, d, m.flange_frame, ts, {0.05, 1e-3, false}), Status::Ok);
  EXPECT_FALSE(ts.regularised);
  EXPECT_LT((ts.Lambda - plain.Lambda).norm(), 1e-12 * plain.Lambda.norm());
}

// Eq. 2.83 against the forward dynamics: a force F u at the point, at rest with
// gravity compensated, accelerates the point along u by F / m_u.
TEST(TaskSpace, ReflectedMassIsTheInverseOfTheAccelerationPerUnitForce) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    TaskSpace ws(m, Bodies::Whole);
    std::mt19937 rng(3);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    for (int s = 0; s < 100; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const int body = static_cast<int>(rng() % m.nv);
      const Vec3 point = test::randomVelocity(m, rng, 0.2).head<3>();
      const Vec3 u = test::randomVelocity(m, rng).head<3>().normalized();
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      double mu = 0;
      const Status st = reflectedMass(m, d, body, point, u, ws, mu);
      if (body < 2 && st != Status::Ok) continue;  // the x/y carriers cannot rotate
      ASSERT_EQ(st, Status::Ok) << label << " body " << body;
      EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
      const Eigen::VectorXd g = d.gravity;
      Eigen::VectorXd tau_ext(m.nv);
      Vec6 wrench = Vec6::Zero();
      wrench.head<3>() = 10.0 * u;
      EXPECT_EQ(wrenchTorques(m, d, body, point, wrench, tau_ext), Status::Ok);
      EXPECT_EQ(forwardDynamics(m, d, q, zero, g, tau_ext), Status::Ok);
      EXPECT_EQ(pointJacobian(m, d, body, point, d.J), Status::Ok);
      const double acc = u.dot(d.J.topRows<3>() * d.qdd);
      EXPECT_NEAR(acc, 10.0 / mu, 1e-9 * std::max(1.0, std::abs(acc))) << label;
    }
  }
}

TEST(TaskSpace, ReflectedMassOfSelectionsUsesTheirBlocks) {
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  std::mt19937 rng(4);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  EXPECT_EQ(crba(m, d, q), Status::Ok);
  const int body = m.frames[m.tool_frame].body;
  const Vec3 point = m.frames[m.tool_frame].placement.p, u = Vec3(0.3, -0.5, 0.2).normalized();
  EXPECT_EQ(pointJacobian(m, d, body, point, d.J), Status::Ok);
  const Eigen::MatrixXd Jt = d.J.topRows<3>();
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole}) {
    TaskSpace ws(m, b);
    double mu = 0;
    ASSERT_EQ(reflectedMass(m, d, body, point, u, ws, mu), Status::Ok);
    const int o = ws.offset, n = ws.n;
    const Eigen::MatrixXd Js = Jt.middleCols(o, n);
    const double expected = 1.0 / (u.transpose() * Js * d.M.block(o, o, n, n).inverse() * Js.transpose() * u)(0);
    EXPECT_NEAR(mu, expected, 1e-9 * expected);
  }
  TaskSpace ws(m, Bodies::Whole);
  double mu = 1;
  EXPECT_EQ(reflectedMass(m, d, body, point, Vec3::Zero(), ws, mu), Status::InvalidSize);
  EXPECT_EQ(mu, 0.0);
  EXPECT_EQ(reflectedMass(m, d, body, point, Vec3(NAN, 0, 0), ws, mu), Status::NonFinite);
}

// Thesis-notes: the base block of a planar body with COM offset c (in V) is
// [[m, 0, -m (cx s + cy c)], [0, m, m (cx c - cy s)], [., ., Izz + m (cx^2 + cy^2)]].
TEST(SubBodies, VehicleBlockIsThePlanarRigidBody) {
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  SubBodyBlocks blocks(m);
  std::mt19937 rng(5);
  const Inertia& ch = m.body_inertia[Model::kChassisBody];
  EXPECT_NEAR(ch.mass, 201.65, 1e-9);  // chassis + 4 wheels: the identified total
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    EXPECT_EQ(crba(m, d, q), Status::Ok);
    ASSERT_EQ(subBodyBlocks(m, d, blocks), Status::Ok);
    const double phi = q[2], c = std::cos(phi), sn = std::sin(phi), cx = ch.com.x(), cy = ch.com.y();
    Eigen::Matrix3d Mv;
    Mv << ch.mass, 0, -ch.mass * (cx * sn + cy * c), 0, ch.mass, ch.mass * (cx * c - cy * sn),
        -ch.mass * (cx * sn + cy * c), ch.mass * (cx * c - cy * sn), ch.I_com(2, 2) + ch.mass * (cx * cx + cy * cy);
    EXPECT_LT((blocks.M_v - Mv).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((blocks.M_v + blocks.M_a_up - d.M.topLeftCorner(3, 3)).cwiseAbs().maxCoeff(), 1e-12);
    // The arm block does not depend on where the base is (eq. 2.47).
    Eigen::VectorXd q2 = q;
    q2.head<3>() << 5.0, -4.0, 1.0;
    const Eigen::MatrixXd Ma = blocks.M_a;
    EXPECT_EQ(crba(m, d, q2), Status::Ok);
    EXPECT_LT((d.M.bottomRightCorner(7, 7) - Ma).cwiseAbs().maxCoeff(), 1e-12);
    // No gravity on the planar base coordinates (eq. 3.1).
    EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
    EXPECT_LT(d.gravity.head<3>().norm(), 1e-9);
  }
}

}  // namespace
}  // namespace omniwbc
