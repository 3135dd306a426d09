#include "omniwbc/sim/metrics_accumulator.hpp"

#include <algorithm>
#include <cmath>

namespace omniwbc {
namespace {

double angleOf(const Vec3& two_eps) { return 2.0 * std::asin(std::min(1.0, 0.5 * two_eps.norm())); }

Vec3 vec3(const double* row, const SimLog::Block& b, int first = 0) { return {row[b.at + first], row[b.at + first + 1], row[b.at + first + 2]}; }

Eigen::Quaterniond quat(const double* row, const SimLog::Block& b) {
  return {row[b.at], row[b.at + 1], row[b.at + 2], row[b.at + 3]};
}

Eigen::Map<const Eigen::VectorXd> block(const double* row, const SimLog::Block& b) { return {row + b.at, b.size}; }

constexpr double kFinalSpeedWindow = 0.5;  // s: final_speed is the largest |qd_i| over the run's last 0.5 s

}  // namespace

void MetricsAccumulator::begin(const Model& model, const Scenario& scenario, const ScenarioTrajectory& trajectory,
                               const SimLog& layout, double planned_end) {
  model_ = &model;
  sc_ = &scenario;
  traj_ = &trajectory;
  log_ = &layout;
  m_ = SimMetrics{};
  n_ = 0;
  t_last_ = 0;
  sum_sq_ = 0;
  over_ = 0;
  sign_ = 0;
  outside_after_ = false;
  last_outside_.reset();
  speed_window_.clear();
  motion_end_seen_ = false;
  base_sq_ = 0;
  const int na = model.armDofs();
  qa0_.setZero(na);
  qa_motion_end_.setZero(na);
  qa_last_.setZero(na);
  // The deflection: the last half of the first push's plateau [start + ramp,
  // end - ramp], cut at the run's planned end (a run that ends early: its part).
  defl_to_ = -1;
  defl_sum_.setZero();
  defl_count_ = 0;
  for (const WrenchProfile& w : scenario.disturbances) {
    if (w.shape != WrenchProfile::Shape::Constant && w.shape != WrenchProfile::Shape::Trapezoid) continue;
    const double a = w.start + w.ramp, b = std::min(w.end - w.ramp, planned_end);
    if (!(b > a)) continue;
    defl_from_ = 0.5 * (a + b);
    defl_to_ = b;
    break;
  }
  const int n_poi = layout.poiCount();
  const auto& pois = scenario.safety.setup.pois;
  m_.pois.assign(static_cast<std::size_t>(n_poi), SimMetrics::Poi{});
  for (int i = 0; i < n_poi && i < static_cast<int>(pois.size()); ++i) m_.pois[static_cast<std::size_t>(i)].name = pois[i].name;
}

void MetricsAccumulator::first(const double* row) {
  const SimLog& log = *log_;
  p0_ = vec3(row, log.pose_p);
  q0_ = quat(row, log.pose_q);
  const Vec3 dp = traj_->finalPosition() - p0_;
  const Eigen::AngleAxisd rot_goal(traj_->finalOrientation() * q0_.inverse());
  L_ = dp.norm();
  theta_ = std::abs(rot_goal.angle());
  translational_ = L_ > 1e-3;
  rotational_ = theta_ > 1e-3;
  u_ = translational_ ? Vec3(dp / L_) : Vec3::UnitX();
  axis_ = rot_goal.angle() < 0 ? Vec3(-rot_goal.axis()) : rot_goal.axis();
  band_ = translational_ ? std::max(0.02 * L_, 1e-3) : std::max(0.02 * theta_, 1e-3);
  const int na = model_->armDofs();
  qa0_ = block(row, log.q).tail(na);
  if (model_->n_base > 0) base0_ = {row[log.q.at], row[log.q.at + 1]};
}

/// Position and orientation errors: largest, rms, final; the largest arm torque.
void MetricsAccumulator::tracking(const double* row) {
  const SimLog& log = *log_;
  e_last_ = vec3(row, log.error);
  eo_last_ = vec3(row, log.error, 3);
  const double ep = e_last_.norm();
  m_.max_position_error_m = std::max(m_.max_position_error_m, ep);
  m_.max_orientation_error_rad = std::max(m_.max_orientation_error_rad, angleOf(eo_last_));
  sum_sq_ += ep * ep;
  for (int j = model_->n_base; j < model_->nv; ++j)
    m_.max_abs_joint_torque_nm = std::max(m_.max_abs_joint_torque_nm, std::abs(row[log.tau.at + j]));
}

/// Overshoot along the whole motion; settling and oscillations after the last leg.
void MetricsAccumulator::settling(const double* row, double t) {
  const SimLog& log = *log_;
  const Vec3 p = vec3(row, log.pose_p);
  double along = 0;  // progress towards the goal, and the error in the same measure
  if (translational_) {
    over_ = std::max(over_, ((p - p0_).dot(u_) - L_) / L_);
    along = (traj_->finalPosition() - p).dot(u_);
  }
  if (rotational_) {
    const Eigen::AngleAxisd rel(quat(row, log.pose_q) * q0_.inverse());
    const double s = rel.angle() * rel.axis().dot(axis_);
    over_ = std::max(over_, (s - theta_) / theta_);
    if (!translational_) along = theta_ - s;
  }
  if (t < traj_->endTime()) return;
  const double err = translational_ ? e_last_.norm() : angleOf(eo_last_);
  if (err > band_) {
    last_outside_ = t;
    outside_after_ = true;
  }
  if (std::abs(along) > 0.1 * band_) {
    const int sg = along > 0 ? 1 : -1;
    if (sign_ != 0 && sg != sign_) ++m_.oscillations;
    sign_ = sg;
  }
}

/// Speed at the end, base travel and tracking, arm posture and motion after the trajectory.
void MetricsAccumulator::motion(const double* row, double t) {
  const SimLog& log = *log_;
  const double speed = block(row, log.qd).cwiseAbs().maxCoeff();
  while (!speed_window_.empty() && speed_window_.back().second <= speed) speed_window_.pop_back();
  speed_window_.emplace_back(t, speed);
  while (speed_window_.front().first < t - kFinalSpeedWindow) speed_window_.pop_front();
  const int na = model_->armDofs();
  qa_last_ = block(row, log.q).tail(na);
  m_.max_posture_deviation_rad = std::max(m_.max_posture_deviation_rad, (qa_last_ - qa0_).cwiseAbs().maxCoeff());
  if (!motion_end_seen_ && t >= traj_->endTime()) {
    motion_end_seen_ = true;
    qa_motion_end_ = qa_last_;
  }
  if (model_->n_base > 0) {
    base_last_ = {row[log.q.at], row[log.q.at + 1]};
    if (sc_->controller.mode != Bodies::Arm) base_sq_ += (vec3(row, log.base_cmd) - vec3(row, log.qd)).squaredNorm();
  }
  if (t >= defl_from_ && t <= defl_to_) {
    defl_sum_ += e_last_;
    ++defl_count_;
  }
}

/// The Safe Motion Unit: the smallest scaling and clock rate, the time some
/// person is within a POI's threshold, and the POIs' speeds there against their limits.
void MetricsAccumulator::safety(const double* row) {
  using C = SimLog::PoiColumn;
  const SimLog& log = *log_;
  m_.min_safety_scaling = std::min(m_.min_safety_scaling, row[log.safetyColumn(SimLog::SafetyColumn::Scaling)]);
  m_.min_time_rate = std::min(m_.min_time_rate, row[log.safetyColumn(SimLog::SafetyColumn::TimeRate)]);
  bool near = false;
  for (int i = 0; i < log.poiCount(); ++i) {
    if (SimLog::poiStateOf(row[log.poiColumn(i, C::State)]) != SimLog::PoiState::WithinThreshold) continue;
    near = true;
    const double v_safe = row[log.poiColumn(i, C::VSafe)];
    if (!(v_safe > 0)) continue;
    SimMetrics::Poi& p = m_.pois[static_cast<std::size_t>(i)];
    const double command = row[log.poiColumn(i, C::VCommand)] / v_safe, actual = row[log.poiColumn(i, C::VActual)] / v_safe;
    p.max_command_ratio = std::max(p.max_command_ratio, command);
    p.max_actual_ratio = std::max(p.max_actual_ratio, actual);
    if (actual > 1.0) ++p.violation_steps;
    m_.max_poi_command_ratio = std::max(m_.max_poi_command_ratio, command);
    m_.max_poi_actual_ratio = std::max(m_.max_poi_actual_ratio, actual);
  }
  if (near) m_.time_within_threshold_s += sc_->plant.dt;
}

void MetricsAccumulator::add(const double* row) {
  const double t = row[log_->t.at];
  if (n_ == 0) first(row);
  tracking(row);
  settling(row, t);
  motion(row, t);
  if (log_->safety.size > 0) safety(row);
  t_last_ = t;
  ++n_;
}

void MetricsAccumulator::finish(bool completed, SimMetrics& m) const {
  if (n_ == 0) return;
  const double rtf = m.real_time_factor;
  m = m_;
  m.real_time_factor = rtf;
  m.rms_position_error_m = std::sqrt(sum_sq_ / static_cast<double>(n_));
  m.final_position_error_m = e_last_.norm();
  m.final_orientation_error_rad = angleOf(eo_last_);
  m.overshoot_ratio = std::max(0.0, over_);
  if (completed) {
    if (!outside_after_) m.settling_time_s = 0.0;
    else if (*last_outside_ < t_last_ - 1e-9) m.settling_time_s = *last_outside_ - traj_->endTime();
  }
  // The window's oldest entries may be older than 0.5 s before the last row.
  for (const auto& [t, v] : speed_window_)
    if (t >= t_last_ - kFinalSpeedWindow) {
      m.final_speed = v;
      break;
    }
  if (model_->n_base > 0) m.base_travel_m = (base_last_ - base0_).norm();
  m.arm_motion_after_trajectory_rad = motion_end_seen_ ? (qa_last_ - qa_motion_end_).cwiseAbs().maxCoeff() : 0.0;
  if (model_->n_base > 0 && sc_->controller.mode != Bodies::Arm)
    m.base_velocity_tracking_rms = std::sqrt(base_sq_ / static_cast<double>(n_));
  if (defl_count_ > 0) m.disturbance_deflection_m = (defl_sum_ / static_cast<double>(defl_count_)).norm();
  for (const SimMetrics::Poi& p : m.pois) m.safety_violation_steps += p.violation_steps;
}

}  // namespace omniwbc
