#include "omniwbc/control/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omniwbc/core/error.hpp"

namespace omniwbc {

namespace {
void require(bool ok, const char* field, const char* problem) {
  if (!ok) throw Error(std::string("trajectory.") + field, problem);
}
}  // namespace

PoseTrajectory::PoseTrajectory(const PoseTrajectorySpec& spec) : law_(spec.law) {
  require(spec.p0.allFinite() && spec.p1.allFinite(), "position", "not finite");
  require(spec.q0.coeffs().allFinite() && spec.q1.coeffs().allFinite(), "orientation", "not finite");
  require(std::abs(spec.q0.norm() - 1) < 1e-6 && std::abs(spec.q1.norm() - 1) < 1e-6, "orientation",
          "quaternion not of unit norm");
  const PathLimits& l = spec.limits;
  require(l.v_max > 0 && l.a_max > 0 && l.w_max > 0 && l.alpha_max > 0, "limits", "must be positive");
  require(std::isfinite(spec.duration) && spec.duration >= 0, "duration", "must be finite and >= 0");
  require(spec.accel_fraction > 0 && spec.accel_fraction <= 0.5, "accel_fraction", "must be in (0, 0.5]");
  p0_ = spec.p0;
  dp_ = spec.p1 - spec.p0;
  q0_ = spec.q0;
  length_ = dp_.norm();
  Eigen::Quaterniond rel = spec.q0.conjugate() * spec.q1;  // in q0's frame
  if (rel.w() < 0) rel.coeffs() = -rel.coeffs();           // the short way
  const Eigen::AngleAxisd aa(rel);
  angle_ = aa.angle();
  if (angle_ > 1e-12) {
    axis_local_ = aa.axis();
    axis_S_ = spec.q0 * axis_local_;  // constant axis of the slerp, in S
  } else {
    angle_ = 0;
  }
  // Largest path rates the limits allow (eq.: v = L sigma', w = theta sigma').
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double sd_max = std::min(length_ > 0 ? l.v_max / length_ : inf, angle_ > 0 ? l.w_max / angle_ : inf);
  const double sdd_max = std::min(length_ > 0 ? l.a_max / length_ : inf, angle_ > 0 ? l.alpha_max / angle_ : inf);
  if (!std::isfinite(sd_max)) {  // no motion at all
    T_ = spec.duration;
    Ta_ = T_ / 2;
    peak_ = 0;
    return;
  }
  if (law_ == TimeLaw::Quintic) {
    // sigma = 10u^3 - 15u^4 + 6u^5: peak sigma' = 15/(8T), peak |sigma''| = 10/(sqrt(3) T^2).
    const double T_min = std::max(15.0 / (8.0 * sd_max), std::sqrt(10.0 / std::sqrt(3.0) / sdd_max));
    T_ = spec.duration > 0 ? spec.duration : T_min;
    return;
  }
  if (spec.duration > 0) {
    T_ = spec.duration;
    Ta_ = spec.accel_fraction * T_;
  } else if (sd_max * sd_max / sdd_max >= 1.0) {  // triangle: the peak speed is never reached
    Ta_ = 1.0 / std::sqrt(sdd_max);
    T_ = 2 * Ta_;
  } else {
    Ta_ = sd_max / sdd_max;
    T_ = Ta_ + 1.0 / sd_max;
  }
  peak_ = 1.0 / (T_ - Ta_);  // area of the trapezoid = 1
}

PathPoint PoseTrajectory::law(double tau) const noexcept {
  PathPoint p;
  if (!(T_ > 0)) {
    p.s = 1;
    return p;
  }
  const double t = std::clamp(std::isfinite(tau) ? tau : 0.0, 0.0, T_);
  if (law_ == TimeLaw::Quintic) {
    const double u = t / T_;
    p.s = u * u * u * (10 - 15 * u + 6 * u * u);
    p.sd = 30 * u * u * (1 - u) * (1 - u) / T_;
    p.sdd = 60 * u * (1 - u) * (1 - 2 * u) / (T_ * T_);
    return p;
  }
  const double acc = peak_ / Ta_;
  if (t < Ta_) {
    p.s = 0.5 * acc * t * t;
    p.sd = acc * t;
    p.sdd = acc;
  } else if (t <= T_ - Ta_) {
    p.s = 0.5 * peak_ * Ta_ + peak_ * (t - Ta_);
    p.sd = peak_;
  } else {
    const double r = T_ - t;
    p.s = 1.0 - 0.5 * acc * r * r;
    p.sd = acc * r;
    p.sdd = t < T_ ? -acc : 0.0;
  }
  return p;
}

DesiredPose PoseTrajectory::at(const PathPoint& pt) const noexcept {
  DesiredPose d;
  d.p = p0_ + pt.s * dp_;
  d.v = pt.sd * dp_;
  d.a = pt.sdd * dp_;
  d.q = q0_ * Eigen::Quaterniond(Eigen::AngleAxisd(pt.s * angle_, axis_local_));
  d.q.normalize();
  d.w = (pt.sd * angle_) * axis_S_;
  d.alpha = (pt.sdd * angle_) * axis_S_;
  return d;
}

void TimeScaling::step(double dt, double s) noexcept {
  const double target = std::isfinite(s) ? std::clamp(s, 0.0, 1.0) : 0.0;
  if (!(dt > 0) || !std::isfinite(dt)) return;
  const double max_step = max_rate_change_ * dt;
  const double next = std::clamp(target, rate_ - max_step, rate_ + max_step);
  rate_dot_ = (next - rate_) / dt;
  tau_ += 0.5 * (rate_ + next) * dt;  // trapezoidal: exact for a piecewise-linear rate
  rate_ = next;
}

PathPoint TimeScaling::apply(const PoseTrajectory& trajectory) const noexcept {
  PathPoint p = trajectory.law(tau_);
  const double sd = p.sd;
  p.sd = sd * rate_;
  p.sdd = p.sdd * rate_ * rate_ + sd * rate_dot_;
  return p;
}

}  // namespace omniwbc
