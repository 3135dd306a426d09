#pragma once
// What the controller measures: the true state delayed by whole plant steps,
// plus white Gaussian noise, then quantised (SensorModel of the scenario); then
// the scenario's sensor faults (FaultEvent: dropouts and a frozen odometry hold
// the last value, spikes add to one step, a torque bias to the measured torques).
#include <vector>

#include <Eigen/Core>

#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/sim/sweep.hpp"

namespace omniwbc {

class Sensor {
 public:
  /// nv coordinates, plant step dt; buffers are allocated here. n_base: the
  /// base's coordinates (the first of q: what a frozen odometry holds).
  Sensor(const SensorModel& model, int nv, double dt, int n_base = 0, std::vector<FaultEvent> faults = {});
  /// Starts the delay line filled with the initial state.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// Pushes the true state of this step and returns the measurement (no allocation).
  void measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// The same at time t (s), with the faults active then.
  void measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t);
  const Eigen::VectorXd& q() const { return q_out_; }
  const Eigen::VectorXd& qd() const { return qd_out_; }
  /// s since the joint state (every coordinate) was last fresh: 0 unless a dropout holds it.
  double age() const { return static_cast<double>(age_steps_) * dt_; }
  /// s since the base's coordinates were last fresh (a dropout or a frozen odometry).
  double baseAge() const { return static_cast<double>(base_age_steps_) * dt_; }
  /// Older than SensorModel::stale_timeout, counted in whole plant steps (a
  /// hold of exactly the timeout is not stale): the joint state, the base's coordinates.
  bool stale() const { return age_steps_ > stale_steps_; }
  bool baseStale() const { return base_age_steps_ > stale_steps_; }
  /// The joint torques a torque sensor reports at time t: `applied` plus the
  /// active torque biases (no allocation; the reference lives until the next call).
  const Eigen::VectorXd& torque(const Eigen::VectorXd& applied, double t);

 private:
  static double quantise(double x, double quantum);
  SensorModel cfg_;
  int delay_steps_ = 0, head_ = 0, n_base_ = 0;
  std::vector<Eigen::VectorXd> q_line_, qd_line_;
  Eigen::VectorXd q_meas_, qd_meas_, q_prev_;
  Eigen::VectorXd q_held_, qd_held_;  // what is published before spikes (held entries keep their value)
  Eigen::VectorXd q_out_, qd_out_, tau_out_;
  std::vector<FaultEvent> faults_;
  double dt_;
  long stale_steps_;  // the plant steps of stale_timeout
  long age_steps_ = 0, base_age_steps_ = 0;
  SweepRandom rng_;  // the library's own generator: the same noise with every standard library
};

}  // namespace omniwbc
