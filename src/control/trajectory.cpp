#include "omniwbc/control/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "omniwbc/core/error.hpp"

namespace omniwbc {

namespace {
void require(bool ok, const char* field, const std::string& problem) {
  if (!ok) throw Error(std::string("trajectory.") + field, problem);
}

/// Shortest T with peak = c x / T^order <= limit (order 1: a rate, 2: an acceleration).
double bound(double c, double x, double limit, int order) noexcept {
  if (!(x > 0) || !std::isfinite(limit)) return 0.0;
  const double t = c * x / limit;
  return order == 1 ? t : std::sqrt(t);
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// x rounded up to 6 significant digits (a duration that suffices as printed).
std::string numberUp(double x) {
  if (!(x > 0) || !std::isfinite(x)) return number(x);
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::ceil(x / scale - 1e-6) * scale);
  return buf;
}
}  // namespace

DurationBounds durationBounds(double length, double angle, TimeLaw law, double f, const PathLimits& l) noexcept {
  // Peak path rates of the time law with a total time T (see PoseTrajectory::law):
  // trapezoid sigma' = 1 / ((1 - f) T), |sigma''| = 1 / (f (1 - f) T^2);
  // quintic sigma' = 15 / (8 T), |sigma''| = 10 / (sqrt(3) T^2). v = L sigma', w = theta sigma'.
  const bool quintic = law == TimeLaw::Quintic;
  const double cv = quintic ? 15.0 / 8.0 : 1.0 / (1.0 - f);
  const double ca = quintic ? 10.0 / std::sqrt(3.0) : 1.0 / (f * (1.0 - f));
  DurationBounds b;
  b.v_max = bound(cv, length, l.v_max, 1);
  b.a_max = bound(ca, length, l.a_max, 2);
  b.w_max = bound(cv, angle, l.w_max, 1);
  b.alpha_max = bound(ca, angle, l.alpha_max, 2);
  return b;
}

std::string durationViolations(const DurationBounds& b, const PathLimits& l, double T) {
  std::string out;
  const auto add = [&](const char* name, double needed, double limit, int order, const char* unit) {
    if (!(needed > T * (1.0 + 1e-9))) return;
    const double peak = limit * (order == 1 ? needed / T : (needed / T) * (needed / T));
    if (!out.empty()) out += "; ";
    out += std::string(name) + " = " + number(limit) + " " + unit + " (the peak would be " + number(peak) + " " +
           unit + ") needs at least " + numberUp(needed) + " s";
  };
  add("v_max", b.v_max, l.v_max, 1, "m/s");
  add("a_max", b.a_max, l.a_max, 2, "m/s^2");
  add("w_max", b.w_max, l.w_max, 1, "rad/s");
  add("alpha_max", b.alpha_max, l.alpha_max, 2, "rad/s^2");
  return out;
}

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
  if (!(length_ > 0 || angle_ > 0)) {  // no motion at all
    T_ = spec.duration;
    Ta_ = T_ / 2;
    peak_ = 0;
    return;
  }
  require(spec.duration > 0 || std::isfinite(sd_max), "limits",
          "infinite: a path without a duration needs a finite v_max (or w_max for a rotation)");
  // A given duration against the limits (its policy).
  double duration = spec.duration;
  if (duration > 0 && spec.duration_policy != DurationPolicy::Keep) {
    const DurationBounds b = durationBounds(length_, angle_, law_, spec.accel_fraction, l);
    if (spec.duration_policy == DurationPolicy::Stretch) {
      duration = std::max(duration, b.shortest());
    } else {
      const std::string v = durationViolations(b, l, duration);
      require(v.empty(), "duration",
              number(duration) + " s is too short for the limits: " + v +
                  " (give a longer duration, raise the limit, or stretch it: DurationPolicy::Stretch)");
    }
  }
  if (law_ == TimeLaw::Quintic) {
    // sigma = 10u^3 - 15u^4 + 6u^5: peak sigma' = 15/(8T), peak |sigma''| = 10/(sqrt(3) T^2).
    const double T_min = std::max(15.0 / (8.0 * sd_max), std::sqrt(10.0 / std::sqrt(3.0) / sdd_max));
    T_ = duration > 0 ? duration : T_min;
    return;
  }
  if (duration > 0) {
    T_ = duration;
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
