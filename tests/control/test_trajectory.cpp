// The SE(3) point-to-point generator and the time-law relaxation.
#include <gtest/gtest.h>

#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/core/error.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc {
namespace {

PoseTrajectorySpec spec(TimeLaw law) {
  PoseTrajectorySpec s;
  s.p0 = Vec3(0.1, -0.2, 0.5);
  s.p1 = Vec3(1.1, 0.8, 0.6);
  s.q0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  s.q1 = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3(0, 1, 1).normalized())) * s.q0;
  s.law = law;
  s.limits = {0.5, 0.4, 0.6, 0.8};
  return s;
}

// Velocity and acceleration are the derivatives of the pose (central differences),
// the end points are met, and the limits hold.
void checkDerivativesAndLimits(const PoseTrajectory& tr, const PoseTrajectorySpec& s) {
  const double T = tr.duration(), h = 1e-6;
  ASSERT_GT(T, 0);
  EXPECT_LT((tr.at(0.0).p - s.p0).norm(), 1e-12);
  EXPECT_LT((tr.at(T).p - s.p1).norm(), 1e-12);
  EXPECT_LT(tr.at(T).q.angularDistance(s.q1), 1e-9);
  EXPECT_LT(tr.at(T).v.norm(), 1e-12);
  double vmax = 0, wmax = 0, amax = 0, alphamax = 0;
  for (int i = 1; i < 200; ++i) {
    const double t = T * i / 200.0 + 1e-4;
    const DesiredPose a = tr.at(t - h), b = tr.at(t + h), c = tr.at(t);
    EXPECT_LT(((b.p - a.p) / (2 * h) - c.v).norm(), 1e-6);
    // omega from the quaternion difference: q_b q_a^-1 = exp(omega 2h)
    const Eigen::AngleAxisd d(b.q * a.q.conjugate());
    EXPECT_LT((d.axis() * d.angle() / (2 * h) - c.w).norm(), 1e-5);
    vmax = std::max(vmax, c.v.norm());
    wmax = std::max(wmax, c.w.norm());
    amax = std::max(amax, c.a.norm());
    alphamax = std::max(alphamax, c.alpha.norm());
  }
  EXPECT_LE(vmax, s.limits.v_max * (1 + 1e-9));
  EXPECT_LE(wmax, s.limits.w_max * (1 + 1e-9));
  EXPECT_LE(amax, s.limits.a_max * (1 + 1e-9));
  EXPECT_LE(alphamax, s.limits.alpha_max * (1 + 1e-9));
  // At least one limit is reached: the time is the shortest the limits allow.
  EXPECT_GT(std::max({vmax / s.limits.v_max, wmax / s.limits.w_max, amax / s.limits.a_max,
                      alphamax / s.limits.alpha_max}),
            0.97);
}

TEST(Trajectory, TrapezoidIsDifferentiableWithinLimitsAndEndsAtTheGoal) {
  const PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  checkDerivativesAndLimits(PoseTrajectory(s), s);
}

TEST(Trajectory, QuinticIsDifferentiableWithinLimitsAndEndsAtTheGoal) {
  const PoseTrajectorySpec s = spec(TimeLaw::Quintic);
  const PoseTrajectory tr(s);
  checkDerivativesAndLimits(tr, s);
  EXPECT_LT(tr.at(0.0).a.norm(), 1e-12);  // quintic: zero acceleration at both ends
  EXPECT_LT(tr.at(tr.duration()).a.norm(), 1e-12);
}

TEST(Trajectory, PositionStaysOnTheStraightLine) {
  const PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  const PoseTrajectory tr(s);
  const Vec3 dir = (s.p1 - s.p0).normalized();
  for (int i = 0; i <= 50; ++i) {
    const Vec3 r = tr.at(tr.duration() * i / 50).p - s.p0;
    EXPECT_LT((r - r.dot(dir) * dir).norm(), 1e-12);
  }
}

TEST(Trajectory, AntipodalGoalQuaternionTakesTheShortWay) {
  PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  s.q1.coeffs() = -s.q1.coeffs();  // the same rotation
  const PoseTrajectory tr(s);
  EXPECT_NEAR(tr.rotationAngle(), 1.0, 1e-9);
}

TEST(Trajectory, GivenDurationIsKept) {
  PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  s.duration = 7.5;
  EXPECT_DOUBLE_EQ(PoseTrajectory(s).duration(), 7.5);
}

TEST(Trajectory, BadSpecificationsAreRejectedWithTheField) {
  PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  s.q1.coeffs() *= 2;
  EXPECT_THROW({ PoseTrajectory t(s); }, Error);
  s = spec(TimeLaw::Trapezoid);
  s.p1.x() = NAN;
  try {
    PoseTrajectory t(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "trajectory.position");
  }
  s = spec(TimeLaw::Trapezoid);
  s.limits.v_max = 0;
  EXPECT_THROW({ PoseTrajectory t(s); }, Error);
}

// Scaling to 0 stops the motion on the same path with a continuous velocity and a
// bounded deceleration; scaling back to 1 finishes the motion at the goal.
TEST(TimeScaling, SlowsDownAlongThePathAndResumes) {
  const PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  const PoseTrajectory tr(s);
  const double dt = 1e-3, rate_change = 2.0;
  TimeScaling clock(rate_change);
  const Vec3 dir = (s.p1 - s.p0).normalized();
  Vec3 v_prev = Vec3::Zero();
  double max_jump = 0, max_acc = 0, t = 0;
  bool stopped = false;
  const double peak = s.limits.v_max;
  for (; t < 60.0; t += dt) {
    const double scale = (t > 2.0 && t < 5.0) ? 0.0 : 1.0;
    clock.step(dt, scale);
    const DesiredPose d = tr.at(clock.apply(tr));
    const Vec3 r = d.p - s.p0;
    EXPECT_LT((r - r.dot(dir) * dir).norm(), 1e-12);
    max_jump = std::max(max_jump, (d.v - v_prev).norm());
    max_acc = std::max(max_acc, d.a.norm());
    v_prev = d.v;
    if (t > 3.0 && t < 5.0) {
      EXPECT_LT(d.v.norm(), 1e-12);
      stopped = true;
    }
    if (clock.tau() >= tr.duration()) break;
  }
  EXPECT_TRUE(stopped);
  EXPECT_LT(max_jump, (s.limits.a_max + peak * rate_change) * dt * 1.01);
  EXPECT_LE(max_acc, s.limits.a_max + peak * rate_change + 1e-9);
  EXPECT_LT((tr.at(clock.apply(tr)).p - s.p1).norm(), 1e-9);
  EXPECT_GT(t, tr.duration() + 3.0 - 1.0);  // about 3 s later than nominal
}

TEST(TimeScaling, IsAllocationFree) {
  const PoseTrajectory tr(spec(TimeLaw::Quintic));
  TimeScaling clock;
  DesiredPose d;
  test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    clock.step(1e-3, i < 500 ? 1.0 : 0.3);
    d = tr.at(clock.apply(tr));
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(d.p.allFinite());
}

}  // namespace
}  // namespace omniwbc
