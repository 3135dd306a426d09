// Mecanum wheel kinematics (eqs. 2.25-2.30) on the shipped RB-KAIROS+ base.
#include <gtest/gtest.h>

#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

constexpr double l = 0.21528, w = 0.2690, r = 0.127;  // robots/rbkairos_panda.yaml

TEST(Mecanum, WheelMatrixIsEq230) {
  const Model m = loadDefaultRobot();
  Eigen::Matrix<double, 4, 3> H;
  H << 1, -1, -l - w, 1, 1, l + w, 1, -1, l + w, 1, 1, -l - w;
  EXPECT_LT((m.wheel_matrix - H / r).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mecanum, PureTwistsGiveTheWheelPatternsOfEq230) {
  const Model m = loadDefaultRobot();
  Eigen::VectorXd s(4);
  // x: all wheels at the same speed, forward.
  ASSERT_EQ(wheelSpeedsFromBodyTwist(m, {1, 0, 0}, s), Status::Ok);
  EXPECT_TRUE(s.isApprox(Eigen::Vector4d::Constant(1 / r)));
  // y: wheels 1 and 3 backward, 2 and 4 forward.
  EXPECT_EQ(wheelSpeedsFromBodyTwist(m, {0, 1, 0}, s), Status::Ok);
  EXPECT_TRUE(s.isApprox(Eigen::Vector4d(-1, 1, -1, 1) / r));
  // yaw: wheels 1 and 4 one way, 2 and 3 the other.
  EXPECT_EQ(wheelSpeedsFromBodyTwist(m, {0, 0, 1}, s), Status::Ok);
  EXPECT_TRUE(s.isApprox(Eigen::Vector4d(-1, 1, 1, -1) * (l + w) / r));
}

TEST(Mecanum, RoundTripIsExact) {
  const Model m = loadDefaultRobot();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::VectorXd s(4);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    Eigen::Vector3d back;
    EXPECT_EQ(wheelSpeedsFromBodyTwist(m, t, s), Status::Ok);
    ASSERT_EQ(bodyTwistFromWheelSpeeds(m, s, back), Status::Ok);
    EXPECT_LT((back - t).norm(), 1e-12);
  }
}

TEST(Mecanum, LeastSquaresTwistMinimisesTheWheelResidual) {
  const Model m = loadDefaultRobot();
  const Eigen::Vector4d s(3.0, 2.5, 3.1, 2.0);  // inconsistent wheel speeds (slip)
  Eigen::Vector3d t;
  EXPECT_EQ(bodyTwistFromWheelSpeeds(m, s, t), Status::Ok);
  const Eigen::Vector4d residual = m.wheel_matrix * t - s;
  // Normal equations: the residual is orthogonal to the columns of H.
  EXPECT_LT((m.wheel_matrix.transpose() * residual).norm(), 1e-12);
  EXPECT_GT(residual.norm(), 1e-3);
}

// Eq. 2.27/2.29: the space-frame form equals H(phi) written out.
TEST(Mecanum, SpaceFrameFormIsEq229) {
  const Model m = loadDefaultRobot();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3, 3);
  Eigen::VectorXd s(4);
  for (int i = 0; i < 50; ++i) {
    const double phi = u(rng);
    const Eigen::Vector3d qd(u(rng), u(rng), u(rng));
    const double c = std::cos(phi), sn = std::sin(phi);
    Eigen::Matrix<double, 4, 3> H;
    H << c + sn, -c + sn, -l - w, c - sn, c + sn, l + w, c + sn, -c + sn, l + w, c - sn, c + sn, -l - w;
    ASSERT_EQ(wheelSpeedsFromBaseRates(m, phi, qd, s), Status::Ok);
    EXPECT_LT((s - H * qd / r).norm(), 1e-12);
    Eigen::Vector3d t;
    EXPECT_EQ(bodyTwistFromWheelSpeeds(m, s, t), Status::Ok);
    EXPECT_LT((baseRatesFromBodyTwist(phi, t) - qd).norm(), 1e-12);
  }
}

// Eq. 2.25: the contact point's velocity minus the driven part lies along the
// free roller direction (-sin g, cos g): the rollers only slide where they can.
TEST(Mecanum, ContactVelocityIsDrivePlusRollerSlip) {
  const Model m = loadDefaultRobot();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd s(4);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    EXPECT_EQ(wheelSpeedsFromBodyTwist(m, t, s), Status::Ok);
    for (int k = 0; k < 4; ++k) {
      const auto& wh = m.wheels[k];
      const Eigen::Vector2d vc(t.x() - t.z() * wh.position.y(), t.y() + t.z() * wh.position.x());
      const Eigen::Vector2d slip = vc - Eigen::Vector2d(s[k] * wh.radius, 0);
      const Eigen::Vector2d roller(-std::sin(wh.roller_angle), std::cos(wh.roller_angle));
      EXPECT_NEAR(slip.x() * roller.y() - slip.y() * roller.x(), 0.0, 1e-12);
    }
  }
}

TEST(Mecanum, BadInputGivesAStatus) {
  const Model m = loadDefaultRobot();
  Eigen::VectorXd s(4), s3(3);
  EXPECT_EQ(wheelSpeedsFromBodyTwist(m, {NAN, 0, 0}, s), Status::NonFinite);
  EXPECT_EQ(wheelSpeedsFromBodyTwist(m, {0, 0, 0}, s3), Status::InvalidSize);
  const Model urdf = loadRobot(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  EXPECT_EQ(wheelSpeedsFromBodyTwist(urdf, {0, 0, 0}, s), Status::NotAvailable);
}

}  // namespace
}  // namespace omniwbc
