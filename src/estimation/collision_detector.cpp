#include "omniwbc/estimation/collision_detector.hpp"

#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {

CollisionDetector::CollisionDetector(const Model& model, Eigen::VectorXd thresholds, int hold, double isolation_fraction)
    : n_base_(model.n_base), thresholds_(std::move(thresholds)), hold_(hold), isolation_(isolation_fraction) {
  if (!(isolation_ > 0 && isolation_ <= 1))
    throw Error("collision detection", cat("isolation_fraction must be in (0, 1], got ", isolation_));
  if (thresholds_.size() != model.armDofs())
    throw Error("collision detection", cat("thresholds: ", thresholds_.size(), " given, the arm has ", model.armDofs(), " joints"));
  for (Eigen::Index i = 0; i < thresholds_.size(); ++i)
    if (!(thresholds_[i] > 0) || !std::isfinite(thresholds_[i]))
      throw Error("collision detection", cat("thresholds[", i, "] must be positive and finite, got ", thresholds_[i]));
  if (hold_ < 1) throw Error("collision detection", cat("hold must be at least 1 cycle, got ", hold_));
}

Status CollisionDetector::update(const Eigen::Ref<const Eigen::VectorXd>& r, bool expected) noexcept {
  ratio_ = 0;
  if (r.size() != thresholds_.size()) return Status::InvalidSize;
  if (!r.allFinite()) return Status::NonFinite;
  int last = -1;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double q = std::abs(r[i]) / thresholds_[i];
    ratio_ = std::max(ratio_, q);
    if (q > 1.0) last = static_cast<int>(i);
  }
  if (expected || last < 0) {
    above_ = 0;
    return Status::Ok;
  }
  if (++above_ >= hold_ && !detected_) {
    detected_ = true;
    // Isolation: the last joint with a significant residual (r grows as one
    // first-order lag for every joint, so the proportions hold as it rises).
    int k = last;
    for (Eigen::Index i = r.size(); i-- > last + 1;)
      if (std::abs(r[i]) > isolation_ * thresholds_[i]) {
        k = static_cast<int>(i);
        break;
      }
    joint_ = n_base_ + k;
  }
  return Status::Ok;
}

void CollisionDetector::clear() noexcept {
  detected_ = false;
  joint_ = -1;
  above_ = 0;
  ratio_ = 0;
}

}  // namespace omniwbc
