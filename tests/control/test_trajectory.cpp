// The SE(3) point-to-point generator and the time-law relaxation.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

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

// ---- A given duration against the limits (issue 15, item 3) ----------------

/// Peaks of |v|, |a|, |w|, |alpha| of the trajectory, sampled (the ground truth:
/// no formula of the generator is used).
struct Peaks {
  double v = 0, a = 0, w = 0, alpha = 0;
};
Peaks sampledPeaks(const PoseTrajectory& tr) {
  Peaks p;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const DesiredPose d = tr.at(tr.duration() * i / n);
    p.v = std::max(p.v, d.v.norm());
    p.a = std::max(p.a, d.a.norm());
    p.w = std::max(p.w, d.w.norm());
    p.alpha = std::max(p.alpha, d.alpha.norm());
  }
  return p;
}
/// The largest ratio peak / limit and its name.
std::pair<double, std::string> worstRatio(const Peaks& p, const PathLimits& l) {
  std::pair<double, std::string> worst{p.v / l.v_max, "v_max"};
  for (const auto& [r, name] : {std::pair{p.a / l.a_max, "a_max"}, std::pair{p.w / l.w_max, "w_max"},
                                std::pair{p.alpha / l.alpha_max, "alpha_max"}})
    if (r > worst.first) worst = {r, name};
  return worst;
}

/// Specs where each limit in turn is the one that binds at a short duration.
std::vector<PoseTrajectorySpec> bindingCases(TimeLaw law) {
  std::vector<PoseTrajectorySpec> cases;
  for (const PathLimits& l : {PathLimits{0.2, 5, 5, 50}, PathLimits{5, 0.1, 5, 50}, PathLimits{5, 5, 0.3, 50},
                              PathLimits{5, 5, 5, 0.2}}) {
    PoseTrajectorySpec s = spec(law);
    s.limits = l;
    s.duration = 1.0;
    cases.push_back(s);
  }
  return cases;
}

TEST(Trajectory, ShortDurationIsRefusedNamingTheLimitAndTheShortestDurationThatKeepsIt) {
  for (TimeLaw law : {TimeLaw::Trapezoid, TimeLaw::Quintic}) {
    for (PoseTrajectorySpec s : bindingCases(law)) {
      // The ground truth: the duration as given exceeds one limit.
      const auto [ratio, name] = worstRatio(sampledPeaks(PoseTrajectory(s)), s.limits);  // Keep
      ASSERT_GT(ratio, 1.5) << name;
      s.duration_policy = DurationPolicy::Refuse;
      std::string message;
      try {
        PoseTrajectory t(s);
        ADD_FAILURE() << "accepted: " << name;
      } catch (const Error& e) {
        EXPECT_EQ(e.where(), "trajectory.duration");
        message = e.problem();
      }
      // The message names the limit ("...: v_max = 0.2 m/s (...) needs at least 9.45 s; ...").
      auto named = message.find(": " + name + " = ");
      if (named == std::string::npos) named = message.find("; " + name + " = ");
      ASSERT_NE(named, std::string::npos) << name << ": " << message;
      // The shortest duration the message gives: accepted, within every limit
      // when sampled, and tight (the limit is reached).
      const auto at = message.find("needs at least ", named);
      ASSERT_NE(at, std::string::npos) << message;
      s.duration = std::stod(message.substr(at + 15));
      const PoseTrajectory ok(s);
      const auto [r_ok, n_ok] = worstRatio(sampledPeaks(ok), s.limits);
      EXPECT_LE(r_ok, 1 + 1e-9) << n_ok << " " << message;
      EXPECT_GT(r_ok, 1 - 1e-4) << n_ok << " " << message;
      EXPECT_EQ(n_ok, name) << message;
      // 0.1 % shorter exceeds it, and is refused.
      s.duration *= 0.999;
      s.duration_policy = DurationPolicy::Keep;
      EXPECT_GT(worstRatio(sampledPeaks(PoseTrajectory(s)), s.limits).first, 1 + 1e-4);
      s.duration_policy = DurationPolicy::Refuse;
      EXPECT_THROW({ PoseTrajectory t(s); }, Error);
    }
  }
}

TEST(Trajectory, ShortDurationIsStretchedToTheShortestWithinTheLimits) {
  for (TimeLaw law : {TimeLaw::Trapezoid, TimeLaw::Quintic}) {
    for (PoseTrajectorySpec s : bindingCases(law)) {
      s.duration_policy = DurationPolicy::Stretch;
      const PoseTrajectory tr(s);
      EXPECT_GT(tr.duration(), 1.5 * s.duration);
      const auto [ratio, name] = worstRatio(sampledPeaks(tr), s.limits);
      EXPECT_LE(ratio, 1 + 1e-9) << name;   // within every limit
      EXPECT_GT(ratio, 1 - 1e-4) << name;   // and no longer than needed
      // The same path: it still starts and ends where it should, at rest.
      EXPECT_LT((tr.at(0.0).p - s.p0).norm(), 1e-12);
      EXPECT_LT((tr.at(tr.duration()).p - s.p1).norm(), 1e-12);
      EXPECT_LT(tr.at(tr.duration()).q.angularDistance(s.q1), 1e-9);
      EXPECT_LT(tr.at(tr.duration()).v.norm(), 1e-12);
      // A duration long enough already is kept.
      s.duration = 2 * tr.duration();
      EXPECT_DOUBLE_EQ(PoseTrajectory(s).duration(), s.duration);
      s.duration_policy = DurationPolicy::Refuse;
      EXPECT_DOUBLE_EQ(PoseTrajectory(s).duration(), s.duration);
    }
  }
}

TEST(Trajectory, DurationBoundsAreZeroWithoutMotionOrLimit) {
  const double inf = std::numeric_limits<double>::infinity();
  const DurationBounds b = durationBounds(0.0, 0.5, TimeLaw::Quintic, 0.25, PathLimits{0.1, 0.1, inf, 0.1});
  EXPECT_EQ(b.v_max, 0.0);
  EXPECT_EQ(b.a_max, 0.0);
  EXPECT_EQ(b.w_max, 0.0);
  EXPECT_GT(b.alpha_max, 0.0);
  EXPECT_EQ(durationViolations(b, PathLimits{0.1, 0.1, inf, 0.1}, 1e3), "");
  // No motion: any duration (nothing to check), and the set point holds.
  PoseTrajectorySpec s = spec(TimeLaw::Trapezoid);
  s.p1 = s.p0;
  s.q1 = s.q0;
  s.duration = 1e-3;
  s.duration_policy = DurationPolicy::Refuse;
  const PoseTrajectory still(s);
  EXPECT_DOUBLE_EQ(still.duration(), 1e-3);
  EXPECT_LT((still.at(5e-4).p - s.p0).norm(), 1e-15);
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
