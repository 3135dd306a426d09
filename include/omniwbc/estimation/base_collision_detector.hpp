#pragma once
// Collision detection on a velocity-controlled base (docs/collision.md): the
// arm's momentum observer cannot feel a force on the chassis (J_c^T F has no
// arm rows), and the base gives no torques. What it gives is its velocity:
// the measured base velocity is compared with a first-order model of the
// base's velocity loop fed the commands it was sent,
//   v_m[k+1] = v_m[k] + (dt / T) (v_cmd[k] - v_m[k]),   r = v_m - v (x, y in S),
// and a contact is detected when |r| stays above the threshold for `hold`
// cycles (a wall, a leg: the chassis is slower than commanded; a push from
// behind: faster). Allocation-free and noexcept after construction.
#include <Eigen/Core>

#include "omniwbc/core/status.hpp"

namespace omniwbc {

class BaseCollisionDetector {
 public:
  /// threshold (m/s), time_constant T (s) > 0, hold >= 1; throws omniwbc::Error otherwise.
  BaseCollisionDetector(double threshold, double time_constant, int hold);

  /// One cycle of dt s: v_cmd the base rates [x-dot, y-dot] (S) commanded over
  /// the last cycle, v the measured ones. While `expected`, nothing is detected
  /// (the model keeps following). Latched until clear(). NonFinite: nothing this cycle.
  Status update(const Eigen::Vector2d& v_cmd, const Eigen::Vector2d& v, double dt, bool expected) noexcept;
  /// Restarts the model at the measured velocity v (and clears the latch).
  void restart(const Eigen::Vector2d& v) noexcept;
  void clear() noexcept;

  bool detected() const noexcept { return detected_; }
  double ratio() const noexcept { return ratio_; }  ///< |r| / threshold this cycle
  const Eigen::Vector2d& residual() const noexcept { return r_; }

 private:
  double threshold_, T_;
  int hold_, above_ = 0;
  Eigen::Vector2d v_model_ = Eigen::Vector2d::Zero(), r_ = Eigen::Vector2d::Zero();
  double ratio_ = 0;
  bool detected_ = false;
};

}  // namespace omniwbc
