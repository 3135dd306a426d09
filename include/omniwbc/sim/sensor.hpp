#pragma once
// What the controller measures: the true state delayed by whole plant steps,
// plus white Gaussian noise, then quantised (SensorModel of the scenario).
#include <vector>

#include <Eigen/Core>

#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/sim/sweep.hpp"

namespace omniwbc {

class Sensor {
 public:
  /// nv coordinates, plant step dt; buffers are allocated here.
  Sensor(const SensorModel& model, int nv, double dt);
  /// Starts the delay line filled with the initial state.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// Pushes the true state of this step and returns the measurement (no allocation).
  void measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  const Eigen::VectorXd& q() const { return q_meas_; }
  const Eigen::VectorXd& qd() const { return qd_meas_; }

 private:
  static double quantise(double x, double quantum);
  SensorModel cfg_;
  int delay_steps_ = 0, head_ = 0;
  std::vector<Eigen::VectorXd> q_line_, qd_line_;
  Eigen::VectorXd q_meas_, qd_meas_, q_prev_;
  double dt_;
  SweepRandom rng_;  // the library's own generator: the same noise with every standard library
};

}  // namespace omniwbc
