#pragma once
// Point-to-point trajectories in SE(3) for the impedance set point (section 3.3):
// a straight line in position and a slerp in orientation, both on one time law
// sigma(tau) in [0, 1], and the time-law relaxation that lets a speed scaling
// s in [0, 1] (from the safety unit) slow the motion along the same path.
#include <algorithm>
#include <string>

#include "omniwbc/control/pose_error.hpp"

namespace omniwbc {

enum class TimeLaw { Trapezoid, Quintic };

/// Cartesian limits of the path (libfranka's are 1.7 m/s, 13 m/s^2, 2.5 rad/s, 25 rad/s^2).
struct PathLimits {
  double v_max = 0.5, a_max = 0.5;      ///< m/s, m/s^2
  double w_max = 0.5, alpha_max = 0.5;  ///< rad/s, rad/s^2
};

/// What a given duration does when the path would exceed the limits with it.
enum class DurationPolicy {
  Keep,    ///< the duration as given; the limits only time a path without one
  Refuse,  ///< omniwbc::Error naming each exceeded limit and the shortest duration within it
  Stretch  ///< the shortest duration within the limits, if the given one is shorter
};

struct PoseTrajectorySpec {
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero();
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity(), q1 = Eigen::Quaterniond::Identity();
  TimeLaw law = TimeLaw::Trapezoid;
  /// Total time; 0 = the shortest time the limits allow.
  double duration = 0.0;
  /// Trapezoid with a given duration: the share of it spent accelerating (and
  /// as much decelerating), in (0, 0.5].
  double accel_fraction = 0.25;
  PathLimits limits;
  /// A given duration against the limits (the scenario files refuse by default;
  /// Keep, the default here, is the behaviour of the callers that set the time).
  DurationPolicy duration_policy = DurationPolicy::Keep;
};

/// The shortest duration of a timed path within each limit: a path of `length`
/// m and `angle` rad on `law` (a trapezoid spending accel_fraction of the time
/// accelerating) peaks at
///   trapezoid: v = L / ((1 - f) T),   a = L / (f (1 - f) T^2)
///   quintic:   v = 15 L / (8 T),      a = 10 L / (sqrt(3) T^2)
/// (the same with theta for w and alpha), so each limit needs T at least the
/// entry below; 0 where the limit does not constrain (no motion, or an
/// infinite limit).
struct DurationBounds {
  double v_max = 0, a_max = 0, w_max = 0, alpha_max = 0;  ///< s
  double shortest() const noexcept { return std::max({v_max, a_max, w_max, alpha_max}); }
};
DurationBounds durationBounds(double length, double angle, TimeLaw law, double accel_fraction,
                              const PathLimits& limits) noexcept;
/// The limits a duration T violates (beyond 1e-9 relative), "; "-separated, each as
/// "v_max = 0.5 m/s (the peak would be 0.938 m/s) needs at least 3.75 s"; empty if none.
std::string durationViolations(const DurationBounds& bounds, const PathLimits& limits, double T);

/// A time law on [0, T]: sigma, sigma', sigma'' (derivatives in the path time).
struct PathPoint {
  double s = 0, sd = 0, sdd = 0;
};

class PoseTrajectory {
 public:
  /// Throws omniwbc::Error on a non-finite or non-unit input, non-positive
  /// limits, or an accel_fraction outside (0, 0.5].
  explicit PoseTrajectory(const PoseTrajectorySpec& spec);

  double duration() const noexcept { return T_; }
  double pathLength() const noexcept { return length_; }  ///< m
  double rotationAngle() const noexcept { return angle_; } ///< rad, the short way
  /// The time law at path time tau (clamped to [0, T]).
  PathPoint law(double tau) const noexcept;
  /// Pose, twist and acceleration at a point of the path with path rates
  /// sigma-dot, sigma-ddot (in real time).
  DesiredPose at(const PathPoint& point) const noexcept;
  /// Nominal timing: at(law(t)).
  DesiredPose at(double t) const noexcept { return at(law(t)); }

 private:
  Vec3 p0_, dp_;
  Eigen::Quaterniond q0_;
  Vec3 axis_local_ = Vec3::UnitZ(), axis_S_ = Vec3::UnitZ();
  double length_ = 0, angle_ = 0;
  TimeLaw law_;
  double T_ = 0, Ta_ = 0, peak_ = 0;  // trapezoid: acceleration time, peak sigma'
};

/// Time-law relaxation: the path clock tau advances at a rate r that follows the
/// requested scaling s in [0, 1] with |r-dot| <= max_rate_change, so the path
/// velocity sigma' r stays continuous and the extra deceleration is bounded by
/// (peak path speed) x max_rate_change. s = 0 stops on the path; s = 1 resumes.
class TimeScaling {
 public:
  explicit TimeScaling(double max_rate_change = 2.0) noexcept : max_rate_change_(max_rate_change) {}
  void reset(double tau = 0.0, double rate = 1.0) noexcept {
    tau_ = tau;
    rate_ = rate;
    rate_dot_ = 0.0;
  }
  /// One step of dt towards the scaling s (NaN counts as 0: stop).
  void step(double dt, double s) noexcept;
  /// A hard cap on the rate (the safety limit once a person is within the
  /// threshold): the rate is cut to max_rate if above; the clock keeps its place.
  void clampRate(double max_rate) noexcept {
    if (rate_ > max_rate) {
      rate_ = std::max(0.0, max_rate);
      rate_dot_ = 0.0;
    }
  }
  double tau() const noexcept { return tau_; }
  double rate() const noexcept { return rate_; }
  double rateDot() const noexcept { return rate_dot_; }
  /// The path point in real time: sigma(tau), sigma' r, sigma'' r^2 + sigma' r-dot.
  PathPoint apply(const PoseTrajectory& trajectory) const noexcept;

 private:
  double max_rate_change_;
  double tau_ = 0.0, rate_ = 1.0, rate_dot_ = 0.0;
};

}  // namespace omniwbc
