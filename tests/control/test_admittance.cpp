// Direct tests of the admittance interface (section 3.3.2, eq. 3.13, thesis
// 5.2.3): admittanceAcceleration(From), BaseAdmittance and ArmAdmittance.
// Ground truth is built independently: R(phi) written out by hand, the mecanum
// rolling condition from the wheel geometry, M and C read from crba /
// coriolisMatrix and solved with Eigen, inverse dynamics (rnea) to construct
// torques that must produce a chosen acceleration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "omniwbc/control/admittance.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "omniwbc/model/arm_only.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// R(phi) of the base (rates in V -> rates in S), written out by hand.
Eigen::Matrix3d rot(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

/// Element-wise clip of x to [-lim, lim].
Eigen::Vector3d clip(const Eigen::Vector3d& x, const Eigen::Vector3d& lim) {
  return x.cwiseMax(-lim).cwiseMin(lim);
}

Eigen::Vector3d uniform3(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

const test::NamedRobot& robot(const std::vector<test::NamedRobot>& robots, const std::string& label) {
  for (const auto& r : robots)
    if (r.label == label) return r;
  throw std::runtime_error("no test robot " + label);
}

// ---------------------------------------------------------------------------
// First stage: eq. 3.13.

TEST(AdmittanceAcceleration, EqualsEq313SolvedFromMassAndCoriolisMatrices) {
  std::mt19937 rng(31);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const Eigen::VectorXd qd = test::randomVelocity(m, rng, 1.0);
      ASSERT_EQ(crba(m, d, q), Status::Ok);
      ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      const Eigen::Vector3d tau_v = uniform3(rng, 200.0), damping = uniform3(rng, 50.0);
      // (M_v + M_a,up) is the base block of M; C_v qd_v the base block of C times the base rates.
      const Eigen::Matrix3d Mb = d.M.topLeftCorner(3, 3);
      const Eigen::Matrix3d Cb = d.C.topLeftCorner(3, 3);
      const Eigen::Vector3d expected = Mb.fullPivLu().solve(tau_v - Cb * qd.head<3>() - damping);
      Eigen::Vector3d qdd;
      ASSERT_EQ(admittanceAcceleration(m, d, qd, tau_v, qdd, damping), Status::Ok) << label;
      EXPECT_LT((qdd - expected).norm(), 1e-9 * (1 + expected.norm())) << label << " sample " << s;
      // Without the damping argument the thesis' law (d = 0).
      const Eigen::Vector3d expected0 = Mb.fullPivLu().solve(tau_v - Cb * qd.head<3>());
      ASSERT_EQ(admittanceAcceleration(m, d, qd, tau_v, qdd), Status::Ok);
      EXPECT_LT((qdd - expected0).norm(), 1e-9 * (1 + expected0.norm())) << label;
    }
  }
}

TEST(AdmittanceAcceleration, IsTheFreeBaseMotionOfInverseDynamicsWithTheArmHeld) {
  // Physical meaning of eq. 3.13, checked without M or C: with the arm held
  // (qd_a = 0, qdd_a = 0) the base rows of the inverse dynamics at
  // qdd = [qdd_cmd; 0] must give back tau_v - d (gravity has no base component:
  // the base joints are horizontal translations and a yaw about the vertical).
  std::mt19937 rng(32);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m), d_id(m);
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      Eigen::VectorXd qd = Eigen::VectorXd::Zero(m.nv);
      qd.head<3>() = uniform3(rng, 1.5);
      ASSERT_EQ(crba(m, d, q), Status::Ok);
      ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      const Eigen::Vector3d tau_v = uniform3(rng, 200.0), damping = uniform3(rng, 30.0);
      Eigen::Vector3d qdd;
      ASSERT_EQ(admittanceAcceleration(m, d, qd, tau_v, qdd, damping), Status::Ok);
      Eigen::VectorXd qdd_full = Eigen::VectorXd::Zero(m.nv);
      qdd_full.head<3>() = qdd;
      ASSERT_EQ(rnea(m, d_id, q, qd, qdd_full), Status::Ok);
      EXPECT_LT((d_id.tau.head<3>() - (tau_v - damping)).norm(), 1e-8 * (1 + tau_v.norm())) << label << " " << s;
    }
  }
}

TEST(AdmittanceAcceleration, FromGivenCoriolisEqualsTheMatrixForm) {
  // admittanceAccelerationFrom with C_v qd_v from coriolisProduct (base rows of
  // C [qd_v; 0]) must agree with admittanceAcceleration using data.C.
  std::mt19937 rng(33);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    for (int s = 0; s < 10; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const Eigen::VectorXd qd = test::randomVelocity(m, rng, 1.0);
      ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      Eigen::VectorXd y = Eigen::VectorXd::Zero(m.nv), cy(m.nv);
      y.head<3>() = qd.head<3>();
      ASSERT_EQ(coriolisProduct(m, d, y, cy), Status::Ok);
      const Eigen::Vector3d tau_v = uniform3(rng, 100.0), damping = uniform3(rng, 10.0);
      Eigen::Vector3d a, b;
      ASSERT_EQ(admittanceAcceleration(m, d, qd, tau_v, a, damping), Status::Ok);
      ASSERT_EQ(admittanceAccelerationFrom(d, cy.head<3>(), tau_v, b, damping), Status::Ok);
      EXPECT_LT((a - b).norm(), 1e-9 * (1 + a.norm())) << label;
    }
  }
}

TEST(AdmittanceAcceleration, RejectsBadInputsWithAZeroCommand) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_panda").model;
  Data d(m);
  std::mt19937 rng(34);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
  ASSERT_EQ(crba(m, d, q), Status::Ok);
  ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
  const Eigen::Vector3d tau_v(10, -5, 2);
  const Eigen::Vector3d garbage(7, 7, 7);
  Eigen::Vector3d out;
  auto call = [&](const Eigen::VectorXd& qd_in, const Eigen::Vector3d& tau, const Eigen::Vector3d& damp) {
    out = garbage;
    return admittanceAcceleration(m, d, qd_in, tau, out, damp);
  };
  // Sanity: the good call succeeds and is not zero (so the zero checks below mean something).
  ASSERT_EQ(call(qd, tau_v, Eigen::Vector3d::Zero()), Status::Ok);
  ASSERT_GT(out.norm(), 0.0);

  EXPECT_EQ(call(Eigen::VectorXd::Zero(m.nv - 1), tau_v, Eigen::Vector3d::Zero()), Status::InvalidSize);
  EXPECT_TRUE(out.isZero(0.0));
  EXPECT_EQ(call(Eigen::VectorXd::Zero(m.nv + 1), tau_v, Eigen::Vector3d::Zero()), Status::InvalidSize);
  EXPECT_TRUE(out.isZero(0.0));
  Eigen::VectorXd qd_nan = qd;
  qd_nan[m.nv - 1] = kNaN;  // an arm entry: not even used by the base block, still rejected
  EXPECT_EQ(call(qd_nan, tau_v, Eigen::Vector3d::Zero()), Status::NonFinite);
  EXPECT_TRUE(out.isZero(0.0));
  EXPECT_EQ(call(qd, Eigen::Vector3d(kNaN, 0, 0), Eigen::Vector3d::Zero()), Status::NonFinite);
  EXPECT_TRUE(out.isZero(0.0));
  EXPECT_EQ(call(qd, tau_v, Eigen::Vector3d(0, kInf, 0)), Status::NonFinite);
  EXPECT_TRUE(out.isZero(0.0));

  // A fixed-base model has no base block.
  const Model arm = armOnly(m);
  Data da(arm);
  out = garbage;
  EXPECT_EQ(admittanceAcceleration(arm, da, Eigen::VectorXd::Zero(arm.nv), tau_v, out), Status::InvalidSize);
  EXPECT_TRUE(out.isZero(0.0));

  // admittanceAccelerationFrom: a mass matrix smaller than 3x3, non-finite inputs, a singular base block.
  Data small(m);
  small.M.resize(2, 2);
  small.M.setIdentity();
  out = garbage;
  EXPECT_EQ(admittanceAccelerationFrom(small, Eigen::Vector3d::Zero(), tau_v, out), Status::InvalidSize);
  EXPECT_TRUE(out.isZero(0.0));
  out = garbage;
  EXPECT_EQ(admittanceAccelerationFrom(d, Eigen::Vector3d(0, 0, kNaN), tau_v, out), Status::NonFinite);
  EXPECT_TRUE(out.isZero(0.0));
  Data sing(m);
  sing.M.setZero();
  out = garbage;
  EXPECT_EQ(admittanceAccelerationFrom(sing, Eigen::Vector3d::Zero(), tau_v, out), Status::Singular);
  EXPECT_TRUE(out.isZero(0.0));
}

// ---------------------------------------------------------------------------
// Second stage: BaseAdmittance.

TEST(BaseAdmittance, IntegratesDtTimesAccelerationExactlyWithoutLimits) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_panda").model;
  BaseAdmittance adm(m);
  EXPECT_TRUE(adm.velocity().isZero(0.0));  // starts at rest
  std::mt19937 rng(35);
  Eigen::Vector3d v = uniform3(rng, 0.5);
  adm.reset(v);
  EXPECT_EQ(adm.velocity(), v);
  std::uniform_real_distribution<double> uphi(-M_PI, M_PI), udt(1e-4, 1e-2);
  for (int k = 0; k < 200; ++k) {
    const double phi = uphi(rng), dt = udt(rng);
    const Eigen::Vector3d a = uniform3(rng, 3.0);
    EXPECT_EQ(adm.step(phi, a, dt, BaseCommandLimits{}), 0u) << k;
    v += dt * a;
    ASSERT_LT((adm.velocity() - v).norm(), 1e-12) << k;
  }
  // Limits far away clip nothing either.
  BaseCommandLimits wide;
  wide.v_max = Eigen::Vector3d::Constant(10.0);
  wide.a_max = Eigen::Vector3d::Constant(100.0);
  adm.reset();
  const Eigen::Vector3d a(1.0, -2.0, 0.5);
  EXPECT_EQ(adm.step(0.7, a, 0.01, wide), 0u);
  EXPECT_LT((adm.velocity() - 0.01 * a).norm(), 1e-15);
}

TEST(BaseAdmittance, VelocityLimitIsAppliedPerVehicleAxisNotPerWorldAxis) {
  const auto robots = test::allTestRobots();
  BaseAdmittance adm(robot(robots, "rbkairos_panda").model);
  const double phi = 0.7, dt = 0.01;
  BaseCommandLimits lim;
  lim.v_max = Eigen::Vector3d(0.5, 0.3, 0.4);

  // Desired twist in V (0.8, 0.1, -0.6): v_x and omega_z over their limits.
  const Eigen::Vector3d want_V(0.8, 0.1, -0.6);
  adm.reset();
  std::uint32_t f = adm.step(phi, rot(phi) * want_V / dt, dt, lim);
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseVelocityClipped));
  const Eigen::Vector3d got_V(0.5, 0.1, -0.4);
  EXPECT_LT((adm.bodyTwist(phi) - got_V).norm(), 1e-12);
  EXPECT_LT((adm.velocity() - rot(phi) * got_V).norm(), 1e-12);
  // Clipping the S components instead would give something else (the test discriminates).
  EXPECT_GT((clip(rot(phi) * want_V, lim.v_max) - rot(phi) * got_V).norm(), 0.05);

  // Inside the limits in S but over v_max,x in V: still clipped.
  const Eigen::Vector3d over_V(0.6, 0.0, 0.0);
  const Eigen::Vector3d over_S = rot(phi) * over_V;
  ASSERT_LT(over_S.head<2>().cwiseAbs().maxCoeff(), 0.5);
  adm.reset();
  f = adm.step(phi, over_S / dt, dt, BaseCommandLimits{Eigen::Vector3d(0.5, 0.5, 1.0), Eigen::Vector3d::Constant(1e9)});
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseVelocityClipped));
  EXPECT_LT((adm.bodyTwist(phi) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);

  // Over a limit in S but inside every V limit: not clipped, no flag.
  const double phi2 = M_PI / 4;
  const Eigen::Vector3d in_V(0.45, 0.45, 0.0);
  const Eigen::Vector3d in_S = rot(phi2) * in_V;
  ASSERT_GT(std::abs(in_S.y()), 0.6);
  adm.reset();
  f = adm.step(phi2, in_S / dt, dt, BaseCommandLimits{Eigen::Vector3d(0.5, 0.5, 1.0), Eigen::Vector3d::Constant(1e9)});
  EXPECT_EQ(f, 0u);
  EXPECT_LT((adm.velocity() - in_S).norm(), 1e-12);

  // Negative side: the sign is kept.
  adm.reset();
  f = adm.step(phi, rot(phi) * Eigen::Vector3d(-0.9, -0.9, 0.9) / dt, dt, lim);
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseVelocityClipped));
  EXPECT_LT((adm.bodyTwist(phi) - Eigen::Vector3d(-0.5, -0.3, 0.4)).norm(), 1e-12);

  // A velocity already at the limit stays there under a further push, and an
  // opposite acceleration leaves it without a flag.
  adm.reset(rot(phi) * Eigen::Vector3d(-0.5, 0, 0));
  f = adm.step(phi, rot(phi) * Eigen::Vector3d(-1, 0, 0), dt, lim);
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseVelocityClipped));
  EXPECT_NEAR(adm.bodyTwist(phi).x(), -0.5, 1e-12);
  f = adm.step(phi, rot(phi) * Eigen::Vector3d(2, 0, 0), dt, lim);
  EXPECT_EQ(f, 0u);
  EXPECT_NEAR(adm.bodyTwist(phi).x(), -0.5 + dt * 2, 1e-12);
}

TEST(BaseAdmittance, AccelerationLimitIsAppliedPerVehicleAxisBeforeIntegrating) {
  const auto robots = test::allTestRobots();
  BaseAdmittance adm(robot(robots, "rbkairos_panda").model);
  const double phi = 0.7, dt = 0.02;
  BaseCommandLimits lim;
  lim.a_max = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::Vector3d v0_V(0.1, -0.2, 0.05);
  const Eigen::Vector3d a_V(-1.5, 1.0, 4.0);  // x and z over
  adm.reset(rot(phi) * v0_V);
  std::uint32_t f = adm.step(phi, rot(phi) * a_V, dt, lim);
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseAccelerationClipped));
  const Eigen::Vector3d expect_V = v0_V + dt * Eigen::Vector3d(-1.0, 1.0, 3.0);
  EXPECT_LT((adm.bodyTwist(phi) - expect_V).norm(), 1e-12);
  EXPECT_LT((adm.velocity() - rot(phi) * expect_V).norm(), 1e-12);
  // Per-S clipping would differ.
  EXPECT_GT((rot(phi) * v0_V + dt * clip(rot(phi) * a_V, lim.a_max) - rot(phi) * expect_V).norm(), 1e-3);

  // Within the V limits (though over a_max,x in S): no flag, exact integration.
  const Eigen::Vector3d a_in_V(0.9, 1.9, -2.9);
  ASSERT_GT(std::abs((rot(phi) * a_in_V).y()), lim.a_max.y());
  adm.reset(rot(phi) * v0_V);
  f = adm.step(phi, rot(phi) * a_in_V, dt, lim);
  EXPECT_EQ(f, 0u);
  EXPECT_LT((adm.bodyTwist(phi) - (v0_V + dt * a_in_V)).norm(), 1e-12);

  // Both limits at once: the acceleration is clipped first, then the velocity.
  lim.v_max = Eigen::Vector3d(0.12, 10, 10);
  adm.reset(rot(phi) * Eigen::Vector3d(0.11, 0, 0));
  f = adm.step(phi, rot(phi) * Eigen::Vector3d(5.0, 0, 0), dt, lim);  // clipped to 1.0 -> 0.11 + 0.02 > 0.12
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseAccelerationClipped | kBaseVelocityClipped));
  EXPECT_LT((adm.bodyTwist(phi) - Eigen::Vector3d(0.12, 0, 0)).norm(), 1e-12);
  // Acceleration clipped, velocity not: 0.0 + 0.02 * 1.0 < 0.12.
  adm.reset();
  f = adm.step(phi, rot(phi) * Eigen::Vector3d(5.0, 0, 0), dt, lim);
  EXPECT_EQ(f, static_cast<std::uint32_t>(kBaseAccelerationClipped));
  EXPECT_LT((adm.bodyTwist(phi) - Eigen::Vector3d(0.02, 0, 0)).norm(), 1e-12);
}

TEST(BaseAdmittance, InvalidInputsLeaveTheCommandUnchanged) {
  const auto robots = test::allTestRobots();
  BaseAdmittance adm(robot(robots, "rbkairos_panda").model);
  const Eigen::Vector3d v0(0.3, -0.1, 0.2);
  adm.reset(v0);
  const Eigen::Vector3d a(1, 2, 3);
  BaseCommandLimits tight;
  tight.v_max = Eigen::Vector3d::Constant(1e-3);  // would clip (and flag) if the step were taken
  EXPECT_EQ(adm.step(0.1, Eigen::Vector3d(kNaN, 0, 0), 0.01, tight), 0u);
  EXPECT_EQ(adm.step(0.1, Eigen::Vector3d(0, kInf, 0), 0.01, tight), 0u);
  EXPECT_EQ(adm.step(0.1, a, 0.0, tight), 0u);
  EXPECT_EQ(adm.step(0.1, a, -0.01, tight), 0u);
  EXPECT_EQ(adm.step(0.1, a, kNaN, tight), 0u);
  EXPECT_EQ(adm.step(kNaN, a, 0.01, tight), 0u);
  EXPECT_EQ(adm.step(kInf, a, 0.01, tight), 0u);
  EXPECT_EQ(adm.velocity(), v0);
  // And a valid step afterwards works from the unchanged state.
  EXPECT_EQ(adm.step(0.0, a, 0.01, BaseCommandLimits{}), 0u);
  EXPECT_LT((adm.velocity() - (v0 + 0.01 * a)).norm(), 1e-15);
}

TEST(BaseAdmittance, BodyTwistAndDampingForceRotateByYaw) {
  const auto robots = test::allTestRobots();
  BaseAdmittance adm(robot(robots, "rbkairos_panda").model);
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> uphi(-M_PI, M_PI), ud(0.0, 100.0);
  for (int k = 0; k < 100; ++k) {
    const double phi = uphi(rng);
    const Eigen::Vector3d qd = uniform3(rng, 1.0);
    adm.reset(qd);
    const Eigen::Matrix3d R = rot(phi);
    EXPECT_LT((adm.bodyTwist(phi) - R.transpose() * qd).norm(), 1e-14);
    // The yaw rate is the same in S and V.
    EXPECT_EQ(adm.bodyTwist(phi).z(), qd.z());
    const Eigen::Vector3d dV(ud(rng), ud(rng), ud(rng));
    const Eigen::Vector3d F = adm.dampingForce(phi, dV);
    EXPECT_LT((F - R * dV.asDiagonal() * R.transpose() * qd).norm(), 1e-12);
    // Dissipative: the power qd . F = sum d_i v_V,i^2 >= 0.
    const Eigen::Vector3d vV = R.transpose() * qd;
    EXPECT_NEAR(qd.dot(F), (dV.array() * vV.array().square()).sum(), 1e-10);
    // Isotropic planar damping does not depend on the yaw.
    const Eigen::Vector3d iso(7.0, 7.0, 3.0);
    EXPECT_LT((adm.dampingForce(phi, iso) - Eigen::Vector3d(7 * qd.x(), 7 * qd.y(), 3 * qd.z())).norm(), 1e-12);
  }
  // At phi = pi/2: a forward twist in V is +y in S.
  adm.reset(Eigen::Vector3d(0, 1.0, 0));
  EXPECT_LT((adm.bodyTwist(M_PI / 2) - Eigen::Vector3d(1.0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((adm.dampingForce(M_PI / 2, Eigen::Vector3d(10, 0, 0)) - Eigen::Vector3d(0, 10, 0)).norm(), 1e-14);
  EXPECT_LT(adm.dampingForce(M_PI / 2, Eigen::Vector3d(0, 10, 10)).norm(), 1e-14);  // no lateral motion in V
}

TEST(BaseAdmittance, WheelSpeedsFollowTheMecanumRollingCondition) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> uphi(-M_PI, M_PI);
  int robots_with_wheels = 0;
  for (const auto& [label, m] : test::allTestRobots()) {
    if (m.wheels.empty()) continue;
    ++robots_with_wheels;
    BaseAdmittance adm(m);
    const int nw = static_cast<int>(m.wheels.size());
    Eigen::VectorXd w(nw), w_ref(nw);
    for (int k = 0; k < 50; ++k) {
      const double phi = uphi(rng);
      const Eigen::Vector3d qd = uniform3(rng, 1.0);
      adm.reset(qd);
      ASSERT_EQ(adm.wheelSpeeds(m, phi, w), Status::Ok) << label;
      // Independently: the contact-point velocity of wheel i in V is
      // (v_x - omega y_i, v_y + omega x_i); the roller at gamma_i lets the wheel
      // roll without slip when r_i omega_i = v_cx + tan(gamma_i) v_cy.
      const Eigen::Vector3d t = rot(phi).transpose() * qd;
      for (int i = 0; i < nw; ++i) {
        const MecanumWheel& wh = m.wheels[i];
        const double vcx = t.x() - t.z() * wh.position.y(), vcy = t.y() + t.z() * wh.position.x();
        w_ref[i] = (vcx + std::tan(wh.roller_angle) * vcy) / wh.radius;
      }
      EXPECT_LT((w - w_ref).norm(), 1e-10 * (1 + w_ref.norm())) << label << " " << k;
      // Round trip through the least-squares inverse gives back the body twist.
      Eigen::Vector3d t_back;
      ASSERT_EQ(bodyTwistFromWheelSpeeds(m, w, t_back), Status::Ok);
      EXPECT_LT((t_back - adm.bodyTwist(phi)).norm(), 1e-10) << label;
    }
    // A pure forward twist turns every wheel forward at v / r.
    adm.reset(rot(0.3) * Eigen::Vector3d(0.5, 0, 0));
    ASSERT_EQ(adm.wheelSpeeds(m, 0.3, w), Status::Ok);
    for (int i = 0; i < nw; ++i) EXPECT_NEAR(w[i], 0.5 / m.wheels[i].radius, 1e-12) << label << " wheel " << i;
    // Wrong output size.
    Eigen::VectorXd wrong(nw + 1);
    EXPECT_EQ(adm.wheelSpeeds(m, 0.3, wrong), Status::InvalidSize);
    EXPECT_EQ(adm.wheelSpeeds(m, kNaN, w), Status::NonFinite);
  }
  EXPECT_GE(robots_with_wheels, 2);  // both shipped robots
}

TEST(BaseAdmittance, WheelSpeedsNotAvailableWithoutWheels) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "test_mobile_arm_urdf").model;
  ASSERT_TRUE(m.wheels.empty());
  BaseAdmittance adm(m);
  adm.reset(Eigen::Vector3d(0.1, 0.2, 0.3));
  Eigen::VectorXd w(4);
  EXPECT_EQ(adm.wheelSpeeds(m, 0.0, w), Status::NotAvailable);
  Eigen::VectorXd none(0);
  EXPECT_EQ(adm.wheelSpeeds(m, 0.0, none), Status::NotAvailable);
}

// ---------------------------------------------------------------------------
// ArmAdmittance.

/// A configuration near the middle of each arm joint's range and a small velocity.
void midState(const Model& m, std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  q = test::randomConfiguration(m, rng);
  qd = test::randomVelocity(m, rng, 0.2);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = m.n_base; i < m.nv; ++i) {
    const JointLimits& l = m.limits[i];
    if (std::isfinite(l.q_min) && std::isfinite(l.q_max)) q[i] = 0.5 * (l.q_min + l.q_max) + u(rng) * (l.q_max - l.q_min);
  }
}

TEST(ArmAdmittance, IntegratesForwardDynamicsOfTheArm) {
  std::mt19937 rng(38);
  int checked = 0;
  for (const auto& [label, m] : test::allTestRobots()) {
    const int o = m.n_base, n = m.armDofs();
    Data d(m), d_id(m);
    ArmAdmittance adm(m);
    EXPECT_EQ(adm.position().size(), n);
    EXPECT_EQ(adm.velocity().size(), n);
    for (int s = 0; s < 20; ++s) {
      Eigen::VectorXd q, qd;
      midState(m, rng, q, qd);
      ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      const double dt = 1e-3;

      // (a) Constructed: tau_a from inverse dynamics with qdd = [0; a] must give qdd_a = a.
      std::uniform_real_distribution<double> ua(-2.0, 2.0);
      Eigen::VectorXd a(n);
      for (int i = 0; i < n; ++i) a[i] = ua(rng);
      Eigen::VectorXd qdd_full = Eigen::VectorXd::Zero(m.nv);
      qdd_full.tail(n) = a;
      ASSERT_EQ(rnea(m, d_id, q, qd, qdd_full), Status::Ok);
      const Eigen::VectorXd tau_a = d_id.tau.tail(n);
      adm.reset(q.tail(n), qd.tail(n));
      ASSERT_EQ(adm.step(m, d, tau_a, dt), 0u) << label;
      const Eigen::VectorXd v_expect = qd.tail(n) + dt * a;
      EXPECT_LT((adm.velocity() - v_expect).norm(), 1e-9 * (1 + v_expect.norm())) << label << " " << s;
      // The position command is the integral of the velocity command sent.
      EXPECT_LT((adm.position() - (q.tail(n) + dt * adm.velocity())).norm(), 1e-14) << label;

      // (b) Pure compensation tau_a = b_a: the velocity holds and the position moves by dt qd.
      adm.reset(q.tail(n), qd.tail(n));
      ASSERT_EQ(adm.step(m, d, d.bias.segment(o, n), dt), 0u);
      EXPECT_LT((adm.velocity() - qd.tail(n)).norm(), 1e-10) << label;
      EXPECT_LT((adm.position() - (q.tail(n) + dt * qd.tail(n))).norm(), 1e-12) << label;

      // (c) Against M_a^-1 (tau_a - b_a) solved here from data.M and data.bias, random torques.
      Eigen::VectorXd tau_r(n);
      for (int i = 0; i < n; ++i) tau_r[i] = d.bias[o + i] + 0.5 * ua(rng);
      const Eigen::MatrixXd Ma = d.M.block(o, o, n, n);
      const Eigen::VectorXd qdd_r = Ma.fullPivLu().solve(tau_r - d.bias.segment(o, n));
      const Eigen::VectorXd v_r = qd.tail(n) + dt * qdd_r;
      bool within = true;  // a light link may reach its velocity limit: then (a) covers the exact path
      for (int i = 0; i < n; ++i) within = within && std::abs(v_r[i]) < m.limits[o + i].qd_max;
      adm.reset(q.tail(n), qd.tail(n));
      const std::uint32_t f = adm.step(m, d, tau_r, dt);
      if (!within) continue;
      ++checked;
      EXPECT_EQ(f, 0u) << label;
      EXPECT_LT((adm.velocity() - v_r).norm(), 1e-9 * (1 + qdd_r.norm())) << label;
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(ArmAdmittance, ClipsAtTheJointVelocityLimit) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_panda").model;
  const int n = m.armDofs(), o = m.n_base;
  Data d(m), d_id(m);
  ArmAdmittance adm(m);
  std::mt19937 rng(39);
  Eigen::VectorXd q, qd;
  midState(m, rng, q, qd);
  ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  const double dt = 1e-3;
  for (int j = 0; j < n; ++j)
    for (double sign : {1.0, -1.0}) {
      const double vmax = m.limits[o + j].qd_max;
      ASSERT_TRUE(std::isfinite(vmax));
      // qdd = sign * 3 vmax / dt on joint j only: v_j would reach ~3 vmax.
      Eigen::VectorXd qdd_full = Eigen::VectorXd::Zero(m.nv);
      qdd_full[o + j] = sign * 3.0 * vmax / dt;
      ASSERT_EQ(rnea(m, d_id, q, qd, qdd_full), Status::Ok);
      adm.reset(q.tail(n), qd.tail(n));
      const std::uint32_t f = adm.step(m, d, d_id.tau.tail(n), dt);
      EXPECT_EQ(f, static_cast<std::uint32_t>(kArmVelocityClipped)) << j;
      EXPECT_DOUBLE_EQ(adm.velocity()[j], sign * vmax) << j;
      for (int i = 0; i < n; ++i) {
        if (i != j) EXPECT_NEAR(adm.velocity()[i], qd[o + i], 1e-6) << j << " " << i;  // the others unaffected
        EXPECT_LE(std::abs(adm.velocity()[i]), m.limits[o + i].qd_max);
      }
      EXPECT_NEAR(adm.position()[j], q[o + j] + dt * sign * vmax, 1e-14);
    }
}

TEST(ArmAdmittance, ClipsAtTheJointPositionLimitAndStops) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_panda").model;
  const int n = m.armDofs(), o = m.n_base;
  Data d(m);
  ArmAdmittance adm(m);
  std::mt19937 rng(40);
  const double dt = 1e-2;
  for (int j = 0; j < n; ++j)
    for (bool upper : {true, false}) {
      const JointLimits& l = m.limits[o + j];
      Eigen::VectorXd q, qd;
      midState(m, rng, q, qd);
      qd.tail(n).setZero();
      q[o + j] = upper ? l.q_max - 1e-4 : l.q_min + 1e-4;
      qd[o + j] = (upper ? 0.5 : -0.5) * l.qd_max;  // dt * qd = 0.01 rad over the remaining 1e-4
      ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      adm.reset(q.tail(n), qd.tail(n));
      const std::uint32_t f = adm.step(m, d, d.bias.segment(o, n), dt);  // compensation: qdd = 0
      EXPECT_EQ(f, static_cast<std::uint32_t>(kArmPositionClipped)) << j << (upper ? " upper" : " lower");
      EXPECT_EQ(adm.position()[j], upper ? l.q_max : l.q_min) << j;
      EXPECT_EQ(adm.velocity()[j], 0.0) << j;  // stopped at the limit
      for (int i = 0; i < n; ++i) {
        EXPECT_GE(adm.position()[i], m.limits[o + i].q_min);
        EXPECT_LE(adm.position()[i], m.limits[o + i].q_max);
      }
    }
  // Velocity and position clipped in the same step: both bits.
  const JointLimits& l0 = m.limits[o];
  Eigen::VectorXd q, qd;
  midState(m, rng, q, qd);
  q[o] = l0.q_max - 1e-4;
  ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  Data d_id(m);
  Eigen::VectorXd qdd_full = Eigen::VectorXd::Zero(m.nv);
  qdd_full[o] = 5.0 * l0.qd_max / dt;
  ASSERT_EQ(rnea(m, d_id, q, qd, qdd_full), Status::Ok);
  adm.reset(q.tail(n), qd.tail(n));
  EXPECT_EQ(adm.step(m, d, d_id.tau.tail(n), dt), static_cast<std::uint32_t>(kArmVelocityClipped | kArmPositionClipped));
  EXPECT_EQ(adm.position()[0], l0.q_max);
  EXPECT_EQ(adm.velocity()[0], 0.0);
}

TEST(ArmAdmittance, ResetAndInvalidInputs) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_ur5e").model;
  const int n = m.armDofs(), o = m.n_base;
  ArmAdmittance adm(m);
  EXPECT_TRUE(adm.position().isZero(0.0));
  EXPECT_TRUE(adm.velocity().isZero(0.0));
  std::mt19937 rng(41);
  Eigen::VectorXd q, qd;
  midState(m, rng, q, qd);
  adm.reset(q.tail(n), qd.tail(n));
  EXPECT_EQ(adm.position(), q.tail(n));
  EXPECT_EQ(adm.velocity(), qd.tail(n));
  // Wrong sizes are ignored, each argument on its own.
  adm.reset(Eigen::VectorXd::Zero(n + 1), Eigen::VectorXd::Ones(n));
  EXPECT_EQ(adm.position(), q.tail(n));
  EXPECT_EQ(adm.velocity(), Eigen::VectorXd::Ones(n));
  adm.reset(q.tail(n), Eigen::VectorXd::Zero(n - 1));
  EXPECT_EQ(adm.velocity(), Eigen::VectorXd::Ones(n));
  adm.reset(q.tail(n), qd.tail(n));

  Data d(m);
  ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  const Eigen::VectorXd tau = d.bias.segment(o, n) + Eigen::VectorXd::Constant(n, 50.0);
  Eigen::VectorXd tau_nan = tau;
  tau_nan[2] = kNaN;
  EXPECT_EQ(adm.step(m, d, Eigen::VectorXd::Zero(n + 1), 1e-3), 0u);
  EXPECT_EQ(adm.step(m, d, tau_nan, 1e-3), 0u);
  EXPECT_EQ(adm.step(m, d, tau, 0.0), 0u);
  EXPECT_EQ(adm.step(m, d, tau, -1e-3), 0u);
  EXPECT_EQ(adm.step(m, d, tau, kNaN), 0u);
  EXPECT_EQ(adm.position(), q.tail(n));
  EXPECT_EQ(adm.velocity(), qd.tail(n));
  // A non-positive-definite arm block: no step.
  Data bad(m);
  bad.M.setZero();
  bad.bias.setZero();
  EXPECT_EQ(adm.step(m, bad, tau, 1e-3), 0u);
  EXPECT_EQ(adm.position(), q.tail(n));
  EXPECT_EQ(adm.velocity(), qd.tail(n));
  // A valid step then moves it.
  adm.step(m, d, tau, 1e-3);
  EXPECT_GT((adm.velocity() - qd.tail(n)).norm(), 0.0);
}

// ---------------------------------------------------------------------------
// Real time.

TEST(Admittance, StepsDoNotAllocate) {
  const auto robots = test::allTestRobots();
  const Model& m = robot(robots, "rbkairos_panda").model;
  const int n = m.armDofs(), o = m.n_base;
  Data d(m);
  std::mt19937 rng(42);
  Eigen::VectorXd q, qd;
  midState(m, rng, q, qd);
  ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
  BaseAdmittance base(m);
  ArmAdmittance arm(m);
  arm.reset(q.tail(n), qd.tail(n));
  BaseCommandLimits lim;
  lim.v_max = Eigen::Vector3d(0.5, 0.5, 0.5);
  lim.a_max = Eigen::Vector3d(1, 1, 1);
  Eigen::VectorXd wheels(static_cast<Eigen::Index>(m.wheels.size()));
  Eigen::VectorXd tau_a = d.bias.segment(o, n) + Eigen::VectorXd::Constant(n, 1.0);
  const Eigen::Vector3d tau_v(50, -20, 5);
  Eigen::Vector3d qdd = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  std::uint32_t flags = 0;
  Status s = Status::Ok;
  double sink = 0;
  {
    test::AllocationScope scope;
    for (int k = 0; k < 100; ++k) {
      s = admittanceAcceleration(m, d, qd, tau_v, qdd, force);
      flags |= base.step(0.01 * k, qdd, 1e-3, lim);  // reaches the limits (flags exercised)
      force = base.dampingForce(0.01 * k, Eigen::Vector3d(10, 10, 5));
      sink += base.bodyTwist(0.01 * k).sum();
      if (base.wheelSpeeds(m, 0.01 * k, wheels) != Status::Ok) s = Status::NotAvailable;
      flags |= arm.step(m, d, tau_a, 1e-3);
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_EQ(s, Status::Ok);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_TRUE(arm.velocity().allFinite());
}

}  // namespace
}  // namespace omniwbc
