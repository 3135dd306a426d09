#include "omniwbc/sim/sensor.hpp"

#include <cmath>

namespace omniwbc {

Sensor::Sensor(const SensorModel& model, int nv, double dt, int n_base, std::vector<FaultEvent> faults)
    : cfg_(model), delay_steps_(static_cast<int>(std::lround(model.delay / dt))), n_base_(n_base),
      q_line_(delay_steps_ + 1, Eigen::VectorXd::Zero(nv)), qd_line_(delay_steps_ + 1, Eigen::VectorXd::Zero(nv)),
      q_meas_(Eigen::VectorXd::Zero(nv)), qd_meas_(Eigen::VectorXd::Zero(nv)), q_prev_(Eigen::VectorXd::Zero(nv)),
      q_held_(Eigen::VectorXd::Zero(nv)), qd_held_(Eigen::VectorXd::Zero(nv)), q_out_(Eigen::VectorXd::Zero(nv)),
      qd_out_(Eigen::VectorXd::Zero(nv)), tau_out_(Eigen::VectorXd::Zero(nv)), faults_(std::move(faults)), dt_(dt),
      stale_steps_(static_cast<long>(std::floor(model.stale_timeout / dt + 1e-6))), rng_(model.seed) {}

void Sensor::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  for (auto& v : q_line_) v = q;
  for (auto& v : qd_line_) v = qd;
  head_ = 0;
  q_meas_ = q_held_ = q_out_ = q;
  qd_meas_ = qd_held_ = qd_out_ = qd;
  q_prev_ = q;
  age_steps_ = base_age_steps_ = 0;
}

double Sensor::quantise(double x, double quantum) { return quantum > 0 ? quantum * std::round(x / quantum) : x; }

void Sensor::measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  measure(q, qd, -1e300);  // before any fault
}

void Sensor::measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) {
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
  // The faults (FaultEvent) on what the controller receives: a dropout holds the
  // chosen signals, a frozen odometry the base's pose and rates, at the value
  // last published; the age says for how long (the controller's staleness input).
  bool hold_q = false, hold_qd = false, hold_base = false;
  for (const FaultEvent& f : faults_) {
    if (!f.active(t)) continue;
    if (f.kind == FaultEvent::Kind::Dropout) {
      hold_q = hold_q || f.q;
      hold_qd = hold_qd || f.qd;
    } else if (f.kind == FaultEvent::Kind::FrozenOdometry) {
      hold_base = true;
    }
  }
  const Eigen::Index nb = n_base_, na = q_meas_.size() - nb;
  if (!hold_q) {  // fresh, but for the base rows a frozen odometry holds
    if (hold_base) q_held_.tail(na) = q_meas_.tail(na);
    else q_held_ = q_meas_;
  }
  if (!hold_qd) {
    if (hold_base) qd_held_.tail(na) = qd_meas_.tail(na);
    else qd_held_ = qd_meas_;
  }
  // Whole steps, so a hold of N steps is N dt (no accumulated rounding).
  age_steps_ = hold_q || hold_qd ? age_steps_ + 1 : 0;
  base_age_steps_ = hold_q || hold_qd || hold_base ? base_age_steps_ + 1 : 0;
  q_out_ = q_held_;
  qd_out_ = qd_held_;
  // Spikes: added for one plant step at start and then every period while active.
  for (const FaultEvent& f : faults_) {
    if (f.kind != FaultEvent::Kind::Spike || f.joint < 0 || f.joint >= q_out_.size()) continue;
    // The first step at or after start; with a period, every step that crosses start + n period while active.
    bool fire = t >= f.start && t - dt_ < f.start;
    if (!fire && f.period > 0 && f.active(t)) {
      const double n_now = std::floor((t - f.start) / f.period + 1e-9);
      const double n_before = std::floor((t - dt_ - f.start) / f.period + 1e-9);
      fire = n_now != n_before;
    }
    if (!fire) continue;
    q_out_[f.joint] += f.spike_q;
    qd_out_[f.joint] += f.spike_qd;
  }
}

const Eigen::VectorXd& Sensor::torque(const Eigen::VectorXd& applied, double t) {
  tau_out_ = applied;
  for (const FaultEvent& f : faults_)
    if (f.kind == FaultEvent::Kind::TorqueBias && f.active(t) && f.bias.size() == tau_out_.size()) tau_out_ += f.bias;
  return tau_out_;
}

}  // namespace omniwbc
