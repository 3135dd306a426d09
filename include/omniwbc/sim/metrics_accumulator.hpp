#pragma once
// The figures of merit read off a run's log, computed online: fed every row in
// order (begin, add, finish), in memory bounded by the run's settings, not by
// its length (docs/simulator.md "Long runs"). The settling band: 2 % of the
// motion, at least 1 mm or 1 mrad.
#include <deque>
#include <optional>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omniwbc/model/model.hpp"
#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/sim/scenario_trajectory.hpp"
#include "omniwbc/sim/sim_log.hpp"
#include "omniwbc/sim/sim_metrics.hpp"

namespace omniwbc {

class MetricsAccumulator {
 public:
  /// Starts a run of `planned_end` simulated s whose rows have `layout`'s columns
  /// (the objects are the simulator's and outlive the run).
  void begin(const Model& model, const Scenario& scenario, const ScenarioTrajectory& trajectory, const SimLog& layout,
             double planned_end);
  /// The next plant step's row.
  void add(const double* row);
  /// The log's figures of a run that ended (completed: as SimResult::completed()).
  void finish(bool completed, SimMetrics& m) const;
  long rows() const { return n_; }

 private:
  void first(const double* row);
  void tracking(const double* row);
  void settling(const double* row, double t);
  void motion(const double* row, double t);
  void safety(const double* row);

  const Model* model_ = nullptr;
  const Scenario* sc_ = nullptr;
  const ScenarioTrajectory* traj_ = nullptr;
  const SimLog* log_ = nullptr;
  SimMetrics m_;  // the running maxima, sums and counts
  long n_ = 0;
  double t_last_ = 0;
  // Tracking: the sum of squared position errors; the last row's errors.
  double sum_sq_ = 0;
  Vec3 e_last_ = Vec3::Zero(), eo_last_ = Vec3::Zero();
  // Settling and overshoot (against the start pose and the trajectory's goal).
  Vec3 p0_ = Vec3::Zero(), u_ = Vec3::UnitX(), axis_ = Vec3::UnitX();
  Eigen::Quaterniond q0_ = Eigen::Quaterniond::Identity();
  double L_ = 0, theta_ = 0, band_ = 0, over_ = 0;
  bool translational_ = false, rotational_ = false, outside_after_ = false;
  int sign_ = 0;
  std::optional<double> last_outside_;
  // Rest and motion: max |qd| of the rows within 0.5 s of the newest (a
  // decreasing deque of (t, value): the sliding maximum), the arm's start
  // posture and its posture when the last leg ended, the base's start.
  std::deque<std::pair<double, double>> speed_window_;
  Eigen::VectorXd qa0_, qa_motion_end_, qa_last_;
  bool motion_end_seen_ = false;
  Eigen::Vector2d base0_ = Eigen::Vector2d::Zero(), base_last_ = Eigen::Vector2d::Zero();
  double base_sq_ = 0;
  // The deflection under the first push with a plateau: its window [from, to].
  double defl_from_ = 0, defl_to_ = -1;
  Vec3 defl_sum_ = Vec3::Zero();
  long defl_count_ = 0;
};

}  // namespace omniwbc
