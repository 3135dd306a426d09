#include "omniwbc/estimation/base_collision_detector.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"

namespace omniwbc {

BaseCollisionDetector::BaseCollisionDetector(double threshold, double time_constant, int hold)
    : threshold_(threshold), T_(time_constant), hold_(hold) {
  if (!(std::isfinite(threshold) && threshold > 0))
    throw Error("observer.base_threshold", "must be positive and finite (m/s)");
  if (!(std::isfinite(time_constant) && time_constant > 0))
    throw Error("observer.base_time_constant", "must be positive and finite (s)");
  if (hold < 1) throw Error("observer.detection_hold", "must be >= 1 cycle");
}

void BaseCollisionDetector::restart(const Eigen::Vector2d& v) noexcept {
  v_model_ = v.allFinite() ? v : Eigen::Vector2d::Zero();
  r_.setZero();
  ratio_ = 0;
  clear();
}

void BaseCollisionDetector::clear() noexcept {
  detected_ = false;
  above_ = 0;
}

Status BaseCollisionDetector::update(const Eigen::Vector2d& v_cmd, const Eigen::Vector2d& v, double dt,
                                     bool expected) noexcept {
  if (!v_cmd.allFinite() || !v.allFinite() || !(std::isfinite(dt) && dt > 0)) return Status::NonFinite;
  // The loop's response to the command held over the last cycle (exact for a first-order lag).
  v_model_ += (1.0 - std::exp(-dt / T_)) * (v_cmd - v_model_);
  r_ = v_model_ - v;
  ratio_ = r_.norm() / threshold_;
  above_ = !expected && ratio_ > 1.0 ? above_ + 1 : 0;
  if (above_ >= hold_) detected_ = true;
  return Status::Ok;
}

}  // namespace omniwbc
