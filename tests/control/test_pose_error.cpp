// Pose error (eqs. 3.5-3.9) against constructed ground truths and finite differences.
#include <gtest/gtest.h>

#include <random>

#include "omniwbc/control/pose_error.hpp"

namespace omniwbc {
namespace {

Eigen::Quaterniond randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(PoseError, IsZeroAtTheDesiredPoseAndHasTheAngleAxisForm) {
  std::mt19937 rng(1);
  for (int s = 0; s < 100; ++s) {
    DesiredPose d;
    d.q = randomQuaternion(rng);
    d.p = Vec3::Random();
    PoseError e;
    ASSERT_EQ(poseError(SE3(d.q.toRotationMatrix(), d.p), Vec6::Zero(), d, e), Status::Ok);
    EXPECT_LT(e.x.norm(), 1e-12);
    // E = D rotated by theta about an axis u given in D, displaced by dp in D:
    // e_t = dp and e_o = 2 sin(theta / 2) u.
    const Vec3 u = Vec3::Random().normalized(), dp = Vec3::Random();
    const double theta = 3.0 * (rng() % 1000) / 1000.0;  // up to 3 rad (< pi: the short way)
    const Mat3 R_SE = d.q.toRotationMatrix() * Eigen::AngleAxisd(theta, u).toRotationMatrix();
    EXPECT_EQ(poseError(SE3(R_SE, d.p + d.q.toRotationMatrix() * dp), Vec6::Zero(), d, e), Status::Ok);
    EXPECT_LT((e.x.head<3>() - dp).norm(), 1e-12);
    EXPECT_LT((e.x.tail<3>() - 2.0 * std::sin(theta / 2) * u).norm(), 1e-12);
  }
}

TEST(PoseError, AntipodalTargetQuaternionTakesTheShortWay) {
  std::mt19937 rng(2);
  for (int s = 0; s < 50; ++s) {
    DesiredPose d;
    d.q = randomQuaternion(rng);
    const Mat3 R_SE = d.q.toRotationMatrix() * Eigen::AngleAxisd(0.4, Vec3::UnitX()).toRotationMatrix();
    PoseError e1, e2;
    EXPECT_EQ(poseError(SE3(R_SE, Vec3::Zero()), Vec6::Zero(), d, e1), Status::Ok);
    d.q.coeffs() = -d.q.coeffs();  // the same orientation, the other hemisphere
    EXPECT_EQ(poseError(SE3(R_SE, Vec3::Zero()), Vec6::Zero(), d, e2), Status::Ok);
    EXPECT_LT((e1.x - e2.x).norm(), 1e-12);
    EXPECT_NEAR(e2.x.tail<3>().norm(), 2 * std::sin(0.2), 1e-12);  // 0.4 rad, not 2 pi - 0.4
    EXPECT_NE(e1.flipped, e2.flipped);
  }
}

/// Moving E and D along smooth paths: the analytic derivatives against central differences.
TEST(PoseError, VelocityErrorAndFeedForwardMatchFiniteDifferences) {
  auto pathE = [](double t) {
    return SE3(Eigen::AngleAxisd(0.3 * t, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
               Vec3(std::sin(t), 0.5 * t * t, std::cos(2 * t)));
  };
  auto pathD = [](double t) {
    DesiredPose d;
    const Vec3 axis = Vec3(-1, 0.5, 2).normalized();
    d.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7 * t * t, axis));
    d.p = Vec3(0.2 * t, std::sin(3 * t), 1.0);
    d.v = Vec3(0.2, 3 * std::cos(3 * t), 0);
    d.a = Vec3(0, -9 * std::sin(3 * t), 0);
    d.w = 1.4 * t * axis;
    d.alpha = 1.4 * axis;
    return d;
  };
  const double h = 1e-6;
  for (double t : {0.1, 0.5, 1.3}) {
    // The twist of E by differences of its path.
    const SE3 Ep = pathE(t + h), Em = pathE(t - h);
    Vec6 twist;
    twist.head<3>() = (Ep.p - Em.p) / (2 * h);
    twist.tail<3>() = rotationLog(Ep.R * Em.R.transpose()) / (2 * h);
    PoseError e, ep, em;
    EXPECT_EQ(poseError(pathE(t), twist, pathD(t), e), Status::Ok);
    Vec6 tw_p = twist, tw_m = twist;  // the twist at t +- h, by the same differences
    {
      const SE3 a = pathE(t + 2 * h), b = pathE(t);
      tw_p << (a.p - b.p) / (2 * h), rotationLog(a.R * b.R.transpose()) / (2 * h);
      const SE3 c = pathE(t), f = pathE(t - 2 * h);
      tw_m << (c.p - f.p) / (2 * h), rotationLog(c.R * f.R.transpose()) / (2 * h);
    }
    EXPECT_EQ(poseError(pathE(t + h), tw_p, pathD(t + h), ep), Status::Ok);
    EXPECT_EQ(poseError(pathE(t - h), tw_m, pathD(t - h), em), Status::Ok);
    // Translational error rate exactly (eq. 3.6); v_t-dot exactly (eq. 3.9).
    EXPECT_LT(((ep.x.head<3>() - em.x.head<3>()) / (2 * h) - e.xd.head<3>()).norm(), 1e-6);
    EXPECT_LT(((ep.v_t - em.v_t) / (2 * h) - e.vd_t).norm(), 1e-5);
    // Orientation: the exact rate of 2 eps_ed is (eta I + [eps]x) w_ed with w_ed = omega_E - omega_D
    // in E's axes (quaternion kinematics, eq. 2.17, of q_ed = q_ds^-1 q_es); eq. 3.6 uses its
    // small-error value ^D w_ed (section 2.1.1), which is e.xd's orientation part.
    const Vec3 eps = e.x.tail<3>() / 2;
    const double eta = std::sqrt(std::max(0.0, 1 - eps.squaredNorm()));
    const Vec3 rate = (ep.x.tail<3>() - em.x.tail<3>()) / (2 * h);
    const Mat3 R_DE = e.R_SD.transpose() * pathE(t).R;
    const Vec3 w_ed_E = R_DE.transpose() * e.xd.tail<3>();
    const Vec3 expected = eta * w_ed_E + eps.cross(w_ed_E);
    EXPECT_LT((rate - expected).norm(), 1e-5) << t;
  }
}

TEST(PoseError, BadInputGivesAStatusAndAZeroError) {
  DesiredPose d;
  PoseError e;
  d.q.coeffs() << 0, 0, 0, 2;  // not unit
  EXPECT_EQ(poseError(SE3(), Vec6::Zero(), d, e), Status::NotUnitQuaternion);
  EXPECT_TRUE(e.x.isZero(0.0));
  d.q = Eigen::Quaterniond::Identity();
  d.p.x() = NAN;
  EXPECT_EQ(poseError(SE3(), Vec6::Zero(), d, e), Status::NonFinite);
  EXPECT_TRUE(e.x.allFinite());
}

}  // namespace
}  // namespace omniwbc
