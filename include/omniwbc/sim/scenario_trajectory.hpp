#pragma once
// The set point of a scenario: its legs chained from the task frame's start
// pose, each a PoseTrajectory (or a jump, for law: step), with the pauses.
#include <vector>

#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/sim/scenario.hpp"

namespace omniwbc {

class ScenarioTrajectory {
 public:
  /// Throws omniwbc::Error (via PoseTrajectory) for an impossible leg.
  ScenarioTrajectory(const Scenario& scenario, const Vec3& p_start, const Eigen::Quaterniond& q_start);
  DesiredPose at(double t) const noexcept;
  /// Time-law relaxation: the pose at path time tau, moving at `rate` path
  /// seconds per second that changes at rate_dot (TimeScaling): v r, a r^2 + v r-dot.
  DesiredPose atScaled(double tau, double rate, double rate_dot) const noexcept;
  double endTime() const noexcept { return end_time_; }  ///< when the last leg ends
  const Vec3& finalPosition() const noexcept { return p_final_; }
  const Eigen::Quaterniond& finalOrientation() const noexcept { return q_final_; }

 private:
  struct Leg {
    double t0 = 0, t1 = 0;  // motion [t0, t1], then the pause
    bool step = false;
    PoseTrajectory path;
  };
  std::vector<Leg> legs_;
  DesiredPose start_;
  Vec3 p_final_;
  Eigen::Quaterniond q_final_;
  double end_time_ = 0;
};

}  // namespace omniwbc
