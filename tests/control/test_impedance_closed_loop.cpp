// The impedance law and the null-space posture task in closed loop with the
// forward dynamics (the Panda alone, fixed base; 1 kHz, semi-implicit Euler).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "omniwbc/control/damping_design.hpp"
#include "omniwbc/control/admittance.hpp"
#include "omniwbc/control/impedance_law.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/model/arm_only.hpp"

namespace omniwbc {
namespace {

struct LoopRun {
  Eigen::VectorXd q, qd;
  PoseError last;
  double rms_position_error = 0;
  double rms_orientation_error = 0;  // |2 eps_ed|
};

/// The task law of a run: eq. 3.9's law with or without the feed-forward, or
/// inertia shaping (eq. 2.61, with Lambda_d = diag(5, 5, 5, 0.2, 0.2, 0.2)).
enum class Law { NoFeedForward, FeedForward, Shaping };

/// Simulates `seconds` of the arm under tau_imp + tau_n, the desired pose given by
/// `target(t)`, with a constant external force at the tool.
template <typename Target>
LoopRun simulate(const Model& m, Eigen::VectorXd q, double seconds, Target target, const Vec3& force, bool feed_forward) {
  return simulate(m, q, seconds, target, force, feed_forward ? Law::FeedForward : Law::NoFeedForward);
}

template <typename Target>
LoopRun simulate(const Model& m, Eigen::VectorXd q, double seconds, Target target, const Vec3& force, Law law) {
  Data d(m);
  TaskSpace ts(m, Bodies::Whole);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(m.nv), tau_imp(m.nv), tau_n(m.nv), work(m.nv), tau_ext(m.nv);
  const Eigen::VectorXd q_posture = q, kp = Eigen::VectorXd::Constant(m.nv, 25.0),
                        kd = Eigen::VectorXd::Constant(m.nv, 10.0);
  Mat6 K = Mat6::Zero();
  K.diagonal() << 800, 800, 800, 60, 60, 60;
  const double dt = 1e-3;
  LoopRun run;
  double sum = 0, sum_r = 0;
  int count = 0;
  const Mat6 Lambda_d = Vec6(5, 5, 5, 0.2, 0.2, 0.2).asDiagonal();
  for (int k = 0; k * dt < seconds; ++k) {
    const DesiredPose des = target(k * dt);
    EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
    EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
    EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, ts), Status::Ok);
    const Vec6 twist = d.J * qd;
    EXPECT_EQ(poseError(d.oMf[m.tool_frame], twist, des, run.last), Status::Ok);
    Mat6 T = Mat6::Zero();
    T.topLeftCorner<3, 3>() = run.last.R_SD;
    T.bottomRightCorner<3, 3>() = run.last.R_SD;
    if (law == Law::Shaping) {
      const Mat6 D = factorizationDamping(Lambda_d, K, Vec6::Ones());
      EXPECT_EQ(impedanceTorqueShaped(m, d, ts, run.last, K, D, Lambda_d.inverse(), Vec6::Zero(), tau_imp),
                Status::Ok);
    } else {
      const Mat6 D = factorizationDamping(T.transpose() * ts.Lambda * T, K, Vec6::Ones());
      EXPECT_EQ(impedanceTorque(m, d, ts, run.last, K, D, law == Law::FeedForward, tau_imp), Status::Ok);
    }
    EXPECT_EQ(nullspaceTorque(m, d, ts, q, qd, q_posture, kp, kd, work, tau_n), Status::Ok);
    Vec6 wrench = Vec6::Zero();
    wrench.head<3>() = force;
    const Frame& tool = m.frames[m.tool_frame];
    EXPECT_EQ(wrenchTorques(m, d, tool.body, tool.placement.p, wrench, tau_ext), Status::Ok);
    EXPECT_EQ(forwardDynamics(m, d, q, qd, tau_imp + tau_n, tau_ext), Status::Ok);
    qd += dt * d.qdd;
    q += dt * qd;
    if (k * dt > 1.0) {
      sum += run.last.x.head<3>().squaredNorm();
      sum_r += run.last.x.tail<3>().squaredNorm();
      ++count;
    }
  }
  run.q = q;
  run.qd = qd;
  run.rms_position_error = count ? std::sqrt(sum / count) : 0.0;
  run.rms_orientation_error = count ? std::sqrt(sum_r / count) : 0.0;
  return run;
}

Model panda() { return armOnly(loadDefaultRobot()); }
Eigen::VectorXd ready() {
  Eigen::VectorXd q(7);
  q << 0, -0.5, 0, -2.0, 0, 1.6, 0.8;
  return q;
}
DesiredPose poseAt(const Model& m, const Eigen::VectorXd& q) {
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  DesiredPose p;
  p.p = d.oMf[m.tool_frame].p;
  p.q = Eigen::Quaterniond(d.oMf[m.tool_frame].R);
  return p;
}

TEST(ImpedanceClosedLoop, FreeMotionConvergesToTheTarget) {
  const Model m = panda();
  DesiredPose goal = poseAt(m, ready());
  goal.p += Vec3(0.05, -0.03, 0.04);
  goal.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized())) * goal.q;
  const LoopRun r = simulate(m, ready(), 4.0, [&](double) { return goal; }, Vec3::Zero(), true);
  EXPECT_LT(r.last.x.head<3>().norm(), 1e-3);
  EXPECT_LT(r.last.x.tail<3>().norm(), 1e-2);
  EXPECT_LT(r.qd.norm(), 1e-2);
}

TEST(ImpedanceClosedLoop, ConstantForceGivesTheDeflectionFOverK) {
  const Model m = panda();
  const DesiredPose goal = poseAt(m, ready());
  const LoopRun r = simulate(m, ready(), 4.0, [&](double) { return goal; }, Vec3(10, 0, 0), true);
  const Vec3 expected = goal.q.toRotationMatrix().transpose() * Vec3(10, 0, 0) / 800.0;  // in D
  EXPECT_LT((r.last.x.head<3>() - expected).norm(), 0.01 * expected.norm());
}

// The feed-forward (added, against the thesis' printed sign) makes tracking of a
// moving target tighter than the same law without it.
TEST(ImpedanceClosedLoop, FeedForwardImprovesTracking) {
  const Model m = panda();
  const DesiredPose start = poseAt(m, ready());
  auto circle = [&](double t) {
    DesiredPose d = start;
    const double w = 2 * M_PI * 0.5, r = 0.05;
    d.p += Vec3(r * std::sin(w * t), r * (1 - std::cos(w * t)), 0);
    d.v = Vec3(r * w * std::cos(w * t), r * w * std::sin(w * t), 0);
    d.a = Vec3(-r * w * w * std::sin(w * t), r * w * w * std::cos(w * t), 0);
    return d;
  };
  const LoopRun with = simulate(m, ready(), 4.0, circle, Vec3::Zero(), true);
  const LoopRun without = simulate(m, ready(), 4.0, circle, Vec3::Zero(), false);
  EXPECT_LT(with.rms_position_error, 0.5 * without.rms_position_error)
      << with.rms_position_error << " vs " << without.rms_position_error;
}

/// A 5 cm, 0.5 Hz circle in the horizontal plane while D turns +-0.5 rad about
/// S's z at 0.5 Hz (omega_D and its rate never both zero): every term of the
/// feed-forward, D's turning (docs/control.md) included, is exercised.
DesiredPose turningCircle(const DesiredPose& start, double t) {
  DesiredPose d = start;
  const double w = 2 * M_PI * 0.5, r = 0.05, A = 0.5;
  d.p += Vec3(r * std::sin(w * t), r * (1 - std::cos(w * t)), 0);
  d.v = Vec3(r * w * std::cos(w * t), r * w * std::sin(w * t), 0);
  d.a = Vec3(-r * w * w * std::sin(w * t), r * w * w * std::cos(w * t), 0);
  const double th = A * std::sin(w * t), thd = A * w * std::cos(w * t), thdd = -A * w * w * std::sin(w * t);
  d.q = Eigen::Quaterniond(Eigen::AngleAxisd(th, Vec3::UnitZ())) * start.q;
  d.w = Vec3(0, 0, thd);
  d.alpha = Vec3(0, 0, thdd);
  return d;
}

// With D turning, the feed-forward must be exact: against the same law
// without it, the tracking RMS (position and orientation) at least 10x smaller.
// Before the turning term was added: 4.3 mm against 4.8 mm (issue 15).
TEST(ImpedanceClosedLoop, FeedForwardTracksACircleWhileDTurns) {
  const Model m = panda();
  const DesiredPose start = poseAt(m, ready());
  auto target = [&](double t) { return turningCircle(start, t); };
  const LoopRun with = simulate(m, ready(), 4.0, target, Vec3::Zero(), Law::FeedForward);
  const LoopRun without = simulate(m, ready(), 4.0, target, Vec3::Zero(), Law::NoFeedForward);
  std::printf("measured: turning circle, RMS position %.3g m with the feed-forward, %.3g m without; "
              "orientation %.3g rad, %.3g rad\n",
              with.rms_position_error, without.rms_position_error, with.rms_orientation_error,
              without.rms_orientation_error);
  EXPECT_LT(with.rms_position_error, 0.1 * without.rms_position_error);
  EXPECT_LT(with.rms_orientation_error, 0.1 * without.rms_orientation_error);
}

// Inertia shaping while moving (eq. 2.61 with the turning term): the error
// dynamics Lambda_d x-ddot + D x-dot + K x = 0 start at rest on the set point's
// path, so the tracking error stays at least 10x below the law without the
// feed-forward on the same path.
TEST(ImpedanceClosedLoop, InertiaShapingTracksACircleWhileDTurns) {
  const Model m = panda();
  const DesiredPose start = poseAt(m, ready());
  auto target = [&](double t) { return turningCircle(start, t); };
  const LoopRun shaped = simulate(m, ready(), 4.0, target, Vec3::Zero(), Law::Shaping);
  const LoopRun without = simulate(m, ready(), 4.0, target, Vec3::Zero(), Law::NoFeedForward);
  std::printf("measured: turning circle, inertia shaping RMS position %.3g m, orientation %.3g rad\n",
              shaped.rms_position_error, shaped.rms_orientation_error);
  EXPECT_LT(shaped.rms_position_error, 0.1 * without.rms_position_error);
  EXPECT_LT(shaped.rms_orientation_error, 0.1 * without.rms_orientation_error);
}

// Eq. 3.13 is the base's own dynamics with the arm held: the RNEA of the whole
// body at (qd_v, 0) and (qdd_cmd, 0) gives back tau_v on the base rows.
TEST(Admittance, CommandedAccelerationIsTheBaseDynamicsWithTheArmHeld) {
  const Model m = loadDefaultRobot();
  Data d(m);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int s = 0; s < 50; ++s) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
    for (int i = 0; i < m.nv; ++i) q[i] = 0.5 * u(rng);
    q[6] = -1.5;
    for (int i = 0; i < 3; ++i) qd[i] = u(rng);
    const Eigen::Vector3d tau_v(100 * u(rng), 100 * u(rng), 20 * u(rng));
    EXPECT_EQ(crba(m, d, q), Status::Ok);
    EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
    Eigen::Vector3d qdd;
    ASSERT_EQ(admittanceAcceleration(m, d, qd, tau_v, qdd), Status::Ok);
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(m.nv);
    acc.head<3>() = qdd;
    EXPECT_EQ(rnea(m, d, q, qd, acc), Status::Ok);
    EXPECT_LT((d.tau.head<3>() - tau_v).norm(), 1e-9 * std::max(1.0, tau_v.norm()));
  }
  Eigen::Vector3d qdd;
  EXPECT_EQ(admittanceAcceleration(m, d, Eigen::VectorXd::Zero(m.nv), Eigen::Vector3d(NAN, 0, 0), qdd),
            Status::NonFinite);
  EXPECT_TRUE(qdd.isZero(0.0));
}

}  // namespace
}  // namespace omniwbc
