#pragma once
// Collision detection and isolation from the momentum observer's residual
// (Haddadin, De Luca, Albu-Schaeffer, "Robot collisions: a survey on detection,
// isolation, and identification", IEEE T-RO 2017, sec. IV-V): a contact is
// detected when a joint's residual leaves its band |r_i| <= threshold_i, and
// isolated to the link of the last joint whose residual is significant (above
// isolation_fraction of its threshold) when it fires: a force on link k gives
// r = J_c^T F with zero rows for the joints after k, so the contact is on that
// link or, where those joints feel no torque from it (a force through their
// axes), a later one. Allocation-free and noexcept after construction
// (docs/control.md, "Collision detection").
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc {

class CollisionDetector {
 public:
  /// thresholds: one per arm joint (N m, > 0 and finite); throws omniwbc::Error
  /// on a wrong size or value. hold: cycles a residual must stay out of its band
  /// before it counts (>= 1; filters a single noisy sample).
  CollisionDetector(const Model& model, Eigen::VectorXd thresholds, int hold = 1, double isolation_fraction = 0.2);

  /// One cycle with the observer's residual (arm joints). While `expected` (an
  /// interaction the user declared, e.g. a push the robot must comply with),
  /// nothing is detected. A detection is latched until clear().
  /// InvalidSize / NonFinite: nothing detected this cycle.
  Status update(const Eigen::Ref<const Eigen::VectorXd>& residual, bool expected) noexcept;
  void clear() noexcept;

  bool detected() const noexcept { return detected_; }
  /// The joint (model coordinate, n_base .. nv-1; body j is its link) in contact: the
  /// last joint out of its band when the detection fired; -1 before.
  int joint() const noexcept { return joint_; }
  /// max_i |r_i| / threshold_i of this cycle (>= 1: out of the band).
  double ratio() const noexcept { return ratio_; }
  const Eigen::VectorXd& thresholds() const noexcept { return thresholds_; }

 private:
  int n_base_ = 0;
  Eigen::VectorXd thresholds_;
  int hold_ = 1, above_ = 0, joint_ = -1;
  double isolation_ = 0.2;
  double ratio_ = 0;
  bool detected_ = false;
};

}  // namespace omniwbc
