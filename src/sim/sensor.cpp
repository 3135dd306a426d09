#include "omniwbc/sim/sensor.hpp"

#include <cmath>

namespace omniwbc {

Sensor::Sensor(const SensorModel& model, int nv, double dt)
    : cfg_(model), delay_steps_(static_cast<int>(std::lround(model.delay / dt))),
      q_line_(delay_steps_ + 1, Eigen::VectorXd::Zero(nv)), qd_line_(delay_steps_ + 1, Eigen::VectorXd::Zero(nv)),
      q_meas_(Eigen::VectorXd::Zero(nv)), qd_meas_(Eigen::VectorXd::Zero(nv)), q_prev_(Eigen::VectorXd::Zero(nv)),
      dt_(dt), rng_(model.seed) {}

void Sensor::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  for (auto& v : q_line_) v = q;
  for (auto& v : qd_line_) v = qd;
  head_ = 0;
  q_meas_ = q;
  qd_meas_ = qd;
  q_prev_ = q;
}

double Sensor::quantise(double x, double quantum) { return quantum > 0 ? quantum * std::round(x / quantum) : x; }

void Sensor::measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  // The line holds the last delay_steps + 1 states; the oldest is read.
  q_line_[head_] = q;
  qd_line_[head_] = qd;
  head_ = (head_ + 1) % static_cast<int>(q_line_.size());
  const Eigen::VectorXd& q_old = q_line_[head_];
  const Eigen::VectorXd& qd_old = qd_line_[head_];
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    double a = q_old[i], b = qd_old[i];
    if (cfg_.noise_q > 0) a += cfg_.noise_q * rng_.normal();
    if (cfg_.noise_qd > 0) b += cfg_.noise_qd * rng_.normal();
    q_meas_[i] = quantise(a, cfg_.quantum_q);
    qd_meas_[i] = cfg_.differentiate_qd ? (q_meas_[i] - q_prev_[i]) / dt_ : quantise(b, cfg_.quantum_qd);
    q_prev_[i] = q_meas_[i];
  }
}

}  // namespace omniwbc
