#pragma once
// What the robot does after a detected collision (Haddadin, De Luca,
// Albu-Schaeffer, "Robot collisions: a survey on detection, isolation, and
// identification", IEEE T-RO 2017, sec. VII "collision reaction"): stop, the
// compliant "admittance" reflex, or a retract along the estimated force. The
// reaction replaces the task set point from the cycle of the detection; its
// motion runs at a time rate (the Safe Motion Unit's scaling, so the smaller
// speed wins). Allocation-free and noexcept after construction
// (docs/collision.md).
#include "omniwbc/control/pose_error.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

struct CollisionReactionConfig {
  enum class Kind { None, Stop, Reflex, Retract } kind = Kind::None;
  /// Stop: the set point's clock goes from full speed to rest in 1 / stop_rate s,
  /// on its path (the caller's clock: sim/simulator.cpp).
  double stop_rate = 2.0;
  /// Reflex: the stiffness drops to stiffness_floor K (0 < floor <= 1) and the
  /// set point, from the measured pose, follows the estimated external wrench
  /// as an admittance: p_D-dot = F-hat / reflex_damping[0], omega_D = m-hat / reflex_damping[1].
  double stiffness_floor = 0.1;
  Eigen::Vector2d reflex_damping{100.0, 10.0};  ///< N s/m, N m s/rad
  /// Reflex and retract: the set point's speed is at most this (m/s; rad/s for rotation).
  double max_speed = 0.25;
  /// Retract: from the measured pose, retract_distance along the estimated force
  /// (its direction when |f-hat| >= min_force; else back along the set point's
  /// velocity at the detection; else none), on a quintic of retract_time s.
  double retract_distance = 0.05;
  double retract_time = 0.5;
  double min_force = 5.0;  ///< N
  /// Stop on a base contact (the chassis detected, docs/collision.md): after the
  /// brake, the base backs off base_back_off m against its motion at the
  /// detection, at most base_back_off_speed m/s, so the chassis leaves the
  /// person instead of resting against them. 0: no back-off (the brake only).
  double base_back_off = 0.0;        ///< m, [0, 1]
  double base_back_off_speed = 0.1;  ///< m/s
};

const char* toString(CollisionReactionConfig::Kind kind) noexcept;

/// Throws omniwbc::Error naming the field of a value out of range.
void checkReactionConfig(const CollisionReactionConfig& config);

class CollisionReaction {
 public:
  explicit CollisionReaction(const CollisionReactionConfig& config);  ///< checkReactionConfig

  /// Starts the reaction (Reflex and Retract) from the measured task pose X, the
  /// set point's velocity at the detection and the estimated wrench at the task
  /// frame ([force; moment], S). Stop and None keep no set point of their own.
  void trigger(const SE3& X, const Vec3& v_desired, const Vec6& wrench) noexcept;
  /// The reaction owns the set point (Reflex or Retract, triggered).
  bool active() const noexcept { return active_; }

  /// One control cycle of dt s at time rate `rate` in [0, 1]. wrench: this
  /// cycle's estimate (the reflex follows it; valid = false: it holds). Returns the set point.
  const DesiredPose& step(double dt, double rate, const Vec6& wrench, bool valid) noexcept;
  /// The set point's motion at rate 1 (what the Safe Motion Unit scales).
  const DesiredPose& nominal() const noexcept { return nominal_; }
  const DesiredPose& desired() const noexcept { return desired_; }
  /// The stiffness factor the reaction asks for (Reflex: the floor; else 1).
  double stiffnessScale() const noexcept;
  /// The retract direction (unit; zero: none).
  const Vec3& direction() const noexcept { return u_; }
  const CollisionReactionConfig& config() const noexcept { return cfg_; }
  void reset() noexcept;

 private:
  CollisionReactionConfig cfg_;
  bool active_ = false;
  double tau_ = 0;  // retract: the reaction's own time
  Vec3 p0_ = Vec3::Zero(), u_ = Vec3::Zero();
  DesiredPose desired_, nominal_;
};

}  // namespace omniwbc
