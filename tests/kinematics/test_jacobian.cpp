// Whole-body Jacobian and J-dot q-dot against central finite differences of the
// forward kinematics, on every test robot, at 100 random states each.
#include <gtest/gtest.h>

#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

constexpr int kSamples = 100;
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-7;

/// Finite-difference Jacobian of a frame: position by central differences,
/// orientation by the rotation vector of R(q+h) R(q-h)^T / (2h).
Matrix6X finiteDifferenceJacobian(const Model& m, const Eigen::VectorXd& q, int frame) {
  Data d(m);
  Matrix6X J(6, m.nv);
  for (int k = 0; k < m.nv; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += kStep;
    qm[k] -= kStep;
    EXPECT_EQ(forwardKinematics(m, d, qp), Status::Ok);
    const SE3 Xp = d.oMf[frame];
    EXPECT_EQ(forwardKinematics(m, d, qm), Status::Ok);
    const SE3 Xm = d.oMf[frame];
    J.block<3, 1>(0, k) = (Xp.p - Xm.p) / (2 * kStep);
    J.block<3, 1>(3, k) = rotationLog(Xp.R * Xm.R.transpose()) / (2 * kStep);
  }
  return J;
}

TEST(Jacobian, MatchesFiniteDifferencesOfForwardKinematics) {
  for (const auto& [label, m] : test::allTestRobots()) {
    std::mt19937 rng(7);
    Data d(m);
    Matrix6X J(6, m.nv);
    double worst = 0;
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      // Every frame of the robot, not only the tool.
      for (int f = 0; f < static_cast<int>(m.frames.size()); f += (s % 3 == 0 ? 1 : 5)) {
        ASSERT_EQ(forwardKinematics(m, d, q), Status::Ok);
        ASSERT_EQ(frameJacobian(m, d, f, J), Status::Ok);
        worst = std::max(worst, (J - finiteDifferenceJacobian(m, q, f)).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst, kTol) << label;
  }
}

TEST(Jacobian, PointOnLinkMatchesFiniteDifferences) {
  for (const auto& [label, m] : test::allTestRobots()) {
    std::mt19937 rng(11);
    Data d(m);
    Matrix6X J(6, m.nv);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const int body = static_cast<int>(rng() % m.nv);
      const Vec3 point = test::randomVelocity(m, rng, 0.3).head<3>();
      EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
      ASSERT_EQ(pointJacobian(m, d, body, point, J), Status::Ok);
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jfd(3, m.nv);
      for (int k = 0; k < m.nv; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp[k] += kStep;
        qm[k] -= kStep;
        EXPECT_EQ(forwardKinematics(m, d, qp), Status::Ok);
        const Vec3 pp = d.oMi[body].act(point);
        EXPECT_EQ(forwardKinematics(m, d, qm), Status::Ok);
        Jfd.col(k) = (pp - d.oMi[body].act(point)) / (2 * kStep);
      }
      ASSERT_LT((J.topRows<3>() - Jfd).cwiseAbs().maxCoeff(), kTol) << label << " body " << body;
    }
  }
}

TEST(Jacobian, JdotQdMatchesFiniteDifferences) {
  for (const auto& [label, m] : test::allTestRobots()) {
    std::mt19937 rng(3);
    Data d(m);
    Matrix6X Jp(6, m.nv), Jm(6, m.nv), Jd(6, m.nv);
    double worst = 0;
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const Eigen::VectorXd qd = test::randomVelocity(m, rng);
      const int f = m.tool_frame;
      EXPECT_EQ(forwardKinematics(m, d, q + kStep * qd), Status::Ok);
      EXPECT_EQ(frameJacobian(m, d, f, Jp), Status::Ok);
      EXPECT_EQ(forwardKinematics(m, d, q - kStep * qd), Status::Ok);
      EXPECT_EQ(frameJacobian(m, d, f, Jm), Status::Ok);
      const Vec6 fd = (Jp - Jm) / (2 * kStep) * qd;
      ASSERT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
      Vec6 jdqd;
      ASSERT_EQ(frameJdotQd(m, d, f, qd, jdqd), Status::Ok);
      worst = std::max(worst, (jdqd - fd).cwiseAbs().maxCoeff());
      // The full J-dot matrix agrees with J-dot q-dot.
      const Frame& fr = m.frames[f];
      ASSERT_EQ(pointJacobianDerivative(m, d, fr.body, fr.placement.p, Jd), Status::Ok);
      EXPECT_LT((Jd * qd - jdqd).cwiseAbs().maxCoeff(), 1e-12) << label;
    }
    EXPECT_LT(worst, kTol) << label;
  }
}

TEST(Jacobian, LocalExpressionIsTheRotatedSpaceJacobian) {
  for (const auto& [label, m] : test::allTestRobots()) {
    std::mt19937 rng(5);
    Data d(m);
    Matrix6X Js(6, m.nv), Jl(6, m.nv);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
    EXPECT_EQ(frameJacobian(m, d, m.tool_frame, Js, Expressed::InS), Status::Ok);
    EXPECT_EQ(frameJacobian(m, d, m.tool_frame, Jl, Expressed::InLocal), Status::Ok);
    const Mat3 R = d.oMf[m.tool_frame].R;
    EXPECT_LT((R * Jl.topRows<3>() - Js.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << label;
    EXPECT_LT((R * Jl.bottomRows<3>() - Js.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << label;
    // Any other frame: the arm base A, via expressInFrame; velocities rotate as vectors.
    Matrix6X Ja = Js;
    const Mat3 R_SA = d.oMf[m.arm_base_frame].R;
    expressInFrame(R_SA, Ja);
    const Eigen::VectorXd qd = test::randomVelocity(m, rng);
    EXPECT_LT((R_SA * (Ja * qd).head<3>() - (Js * qd).head<3>()).norm(), 1e-12) << label;
  }
}

// Eq. 2.41: J = [V_v(q_a) J_v, V_a(q_v) J_a(q_a)], V_v = [I -[p_ve]; 0 I], V_a = diag(R_SA, R_SA).
TEST(Jacobian, WholeBodyJacobianHasTheStructureOfEq241) {
  for (const auto& [label, m] : test::allTestRobots()) {
    if (m.arm_base_frame < 0) continue;
    std::mt19937 rng(9);
    Data d(m);
    Matrix6X J(6, m.nv), Ja(6, m.armDofs());
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
      EXPECT_EQ(frameJacobian(m, d, m.tool_frame, J), Status::Ok);
      ASSERT_EQ(armJacobian(m, d, m.tool_frame, Ja), Status::Ok);
      const Vec3 p_ve = d.oMf[m.tool_frame].p - d.oMf[m.vehicle_frame].p;
      Mat6 Vv = Mat6::Identity();
      Vv.block<3, 3>(0, 3) = -skew(p_ve);
      const Mat3 R_SA = d.oMf[m.arm_base_frame].R;
      Mat6 Va = Mat6::Zero();
      Va.block<3, 3>(0, 0) = R_SA;
      Va.block<3, 3>(3, 3) = R_SA;
      EXPECT_LT((J.leftCols<3>() - Vv * vehicleJacobian()).cwiseAbs().maxCoeff(), 1e-12) << label;
      EXPECT_LT((J.rightCols(m.armDofs()) - Va * Ja).cwiseAbs().maxCoeff(), 1e-12) << label;
    }
  }
}

TEST(Jacobian, BadIndicesAndSizesGiveAStatus) {
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  Matrix6X J(6, m.nv), Jwrong(6, m.nv - 1);
  EXPECT_EQ(forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  EXPECT_EQ(frameJacobian(m, d, -1, J), Status::UnknownIndex);
  EXPECT_EQ(frameJacobian(m, d, static_cast<int>(m.frames.size()), J), Status::UnknownIndex);
  EXPECT_EQ(frameJacobian(m, d, m.tool_frame, Jwrong), Status::InvalidSize);
  EXPECT_EQ(pointJacobian(m, d, 0, Vec3(NAN, 0, 0), J), Status::NonFinite);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(forwardKinematics(m, d, q), Status::NonFinite);
  EXPECT_EQ(forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nv + 1)), Status::InvalidSize);
}

}  // namespace
}  // namespace omniwbc
