#include "omniwbc/control/collision_reaction.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {
namespace {

/// v scaled down to |v| <= limit.
Vec3 capped(const Vec3& v, double limit) noexcept {
  const double n = v.norm();
  return n > limit ? Vec3(v * (limit / n)) : v;
}

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw Error(cat("collision reaction: ", field), what);
}

}  // namespace

const char* toString(CollisionReactionConfig::Kind kind) noexcept {
  switch (kind) {
    case CollisionReactionConfig::Kind::None: return "none";
    case CollisionReactionConfig::Kind::Stop: return "stop";
    case CollisionReactionConfig::Kind::Reflex: return "reflex";
    case CollisionReactionConfig::Kind::Retract: return "retract";
  }
  return "unknown";
}

void checkReactionConfig(const CollisionReactionConfig& c) {
  require(std::isfinite(c.stop_rate) && c.stop_rate > 0, "stop_rate", "must be positive and finite (1/s)");
  require(std::isfinite(c.stiffness_floor) && c.stiffness_floor > 0 && c.stiffness_floor <= 1, "stiffness_floor",
          "must be in (0, 1] (a fraction of K)");
  require(c.reflex_damping.allFinite() && (c.reflex_damping.array() > 0).all(), "reflex_damping",
          "must be positive and finite (N s/m, N m s/rad)");
  require(std::isfinite(c.max_speed) && c.max_speed > 0, "max_speed", "must be positive and finite (m/s)");
  require(std::isfinite(c.retract_distance) && c.retract_distance >= 0 && c.retract_distance <= 1, "retract_distance",
          "must be in [0, 1] m");
  require(std::isfinite(c.retract_time) && c.retract_time > 0, "retract_time", "must be positive and finite (s)");
  require(std::isfinite(c.min_force) && c.min_force >= 0, "min_force", "must be finite and >= 0 (N)");
  require(std::isfinite(c.base_back_off) && c.base_back_off >= 0 && c.base_back_off <= 1, "base_back_off",
          "must be in [0, 1] m");
  require(std::isfinite(c.base_back_off_speed) && c.base_back_off_speed > 0, "base_back_off_speed",
          "must be positive and finite (m/s)");
  // The retract's peak speed (quintic: 15/8 d/T) must respect max_speed.
  require(1.875 * c.retract_distance / c.retract_time <= c.max_speed * (1 + 1e-12), "retract_time",
          "too short: the retract's peak speed 1.875 retract_distance / retract_time exceeds max_speed");
}

CollisionReaction::CollisionReaction(const CollisionReactionConfig& config) : cfg_(config) {
  checkReactionConfig(cfg_);
}

void CollisionReaction::reset() noexcept {
  active_ = false;
  tau_ = 0;
  u_.setZero();
  desired_ = DesiredPose{};
  nominal_ = DesiredPose{};
}

double CollisionReaction::stiffnessScale() const noexcept {
  return active_ && cfg_.kind == CollisionReactionConfig::Kind::Reflex ? cfg_.stiffness_floor : 1.0;
}

void CollisionReaction::trigger(const SE3& X, const Vec3& v_desired, const Vec6& wrench) noexcept {
  using K = CollisionReactionConfig::Kind;
  if (cfg_.kind != K::Reflex && cfg_.kind != K::Retract) return;
  if (!X.p.allFinite() || !X.R.allFinite()) return;  // no pose to start from: the caller's clock still stops
  reset();
  active_ = true;
  p0_ = X.p;
  desired_.p = X.p;
  desired_.q = Eigen::Quaterniond(X.R).normalized();
  nominal_ = desired_;
  if (cfg_.kind == K::Retract) {
    const Vec3 f = wrench.head<3>();
    if (f.allFinite() && f.norm() >= cfg_.min_force && f.norm() > 0) u_ = f.normalized();
    else if (v_desired.allFinite() && v_desired.norm() > 1e-9) u_ = -v_desired.normalized();
  }
}

const DesiredPose& CollisionReaction::step(double dt, double rate, const Vec6& wrench, bool valid) noexcept {
  if (!active_) return desired_;
  rate = std::isfinite(rate) ? std::clamp(rate, 0.0, 1.0) : 0.0;
  if (!(std::isfinite(dt) && dt > 0)) dt = 0;
  if (cfg_.kind == CollisionReactionConfig::Kind::Reflex) {
    // The admittance reflex: x_D-dot = F-hat / d, capped, at the time rate.
    const bool ok = valid && wrench.allFinite();
    const Vec3 v = ok ? capped(wrench.head<3>() / cfg_.reflex_damping[0], cfg_.max_speed) : Vec3::Zero();
    const Vec3 w = ok ? capped(wrench.tail<3>() / cfg_.reflex_damping[1], cfg_.max_speed) : Vec3::Zero();
    nominal_.v = v;
    nominal_.w = w;
    desired_.v = rate * v;
    desired_.w = rate * w;
    desired_.p += dt * desired_.v;
    const double angle = dt * desired_.w.norm();
    if (angle > 0)
      desired_.q = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, desired_.w.normalized())) * desired_.q).normalized();
    nominal_.p = desired_.p;
    nominal_.q = desired_.q;
    desired_.a.setZero();
    desired_.alpha.setZero();
    return desired_;
  }
  // Retract: p_D = p_0 + u d s(tau / T), s the quintic 10 x^3 - 15 x^4 + 6 x^5, tau at the time rate.
  const double T = cfg_.retract_time, d = cfg_.retract_distance;
  tau_ = std::min(T, tau_ + rate * dt);
  const double x = tau_ / T;
  const double s = x * x * x * (10 + x * (-15 + 6 * x));
  const double sd = 30 * x * x * (1 - x) * (1 - x) / T;
  const double sdd = 60 * x * (1 - x) * (1 - 2 * x) / (T * T);
  desired_.p = p0_ + u_ * (d * s);
  nominal_.p = desired_.p;
  nominal_.v = u_ * (d * sd);
  nominal_.a = u_ * (d * sdd);
  desired_.v = rate * nominal_.v;
  desired_.a = rate * rate * nominal_.a;
  desired_.w.setZero();
  desired_.alpha.setZero();
  return desired_;
}

}  // namespace omniwbc
