#include "omniwbc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace omniwbc {
namespace {

double angleOf(const Vec3& two_eps) { return 2.0 * std::asin(std::min(1.0, 0.5 * two_eps.norm())); }

Eigen::Quaterniond quat(const SimLog& log, int r, const SimLog::Block& b) {
  return {log.at(r, b, 0), log.at(r, b, 1), log.at(r, b, 2), log.at(r, b, 3)};
}

/// What every stage reads: the record of a run that has at least one row.
struct Run {
  const SimLog& log;
  const Model& model;
  const Scenario& sc;
  const ScenarioTrajectory& traj;
  const SimResult& result;
  int n = 0, last = 0;  ///< rows, the last row
  double t_end = 0;     ///< the time of the last row
};

/// Position and orientation errors: largest, rms, final.
void trackingErrors(const Run& run, SimMetrics& m) {
  const SimLog& log = run.log;
  double sum_sq = 0;
  for (int r = 0; r < run.n; ++r) {
    const double ep = log.vec<3>(r, log.error).norm();
    m.max_position_error_m = std::max(m.max_position_error_m, ep);
    m.max_orientation_error_rad = std::max(m.max_orientation_error_rad, angleOf(log.vec<3>(r, log.error, 3)));
    sum_sq += ep * ep;
  }
  m.rms_position_error_m = std::sqrt(sum_sq / run.n);
  m.final_position_error_m = log.vec<3>(run.last, log.error).norm();
  m.final_orientation_error_rad = angleOf(log.vec<3>(run.last, log.error, 3));
}

/// The largest applied arm joint torque.
void jointTorques(const Run& run, SimMetrics& m) {
  for (int r = 0; r < run.n; ++r)
    for (int j = run.model.n_base; j < run.model.nv; ++j)
      m.max_abs_joint_torque_nm = std::max(m.max_abs_joint_torque_nm, std::abs(run.log.at(r, run.log.tau, j)));
}

/// Overshoot along the whole motion; settling time and oscillations after the last leg.
void settlingAndOvershoot(const Run& run, SimMetrics& m) {
  const SimLog& log = run.log;
  const ScenarioTrajectory& traj = run.traj;
  const Vec3 p0 = log.vec<3>(0, log.pose_p);
  const Eigen::Quaterniond q0 = quat(log, 0, log.pose_q);
  const Vec3 dp = traj.finalPosition() - p0;
  const Eigen::AngleAxisd rot_goal(traj.finalOrientation() * q0.inverse());
  const double L = dp.norm(), theta = std::abs(rot_goal.angle());
  const bool translational = L > 1e-3;
  const bool rotational = theta > 1e-3;
  const Vec3 u = translational ? Vec3(dp / L) : Vec3::UnitX();
  const Vec3 axis = rot_goal.angle() < 0 ? Vec3(-rot_goal.axis()) : rot_goal.axis();
  double over = 0;
  const double t_motion_end = traj.endTime();
  const double band = translational ? std::max(0.02 * L, 1e-3) : std::max(0.02 * theta, 1e-3);
  const double osc_threshold = 0.1 * band;
  int sign = 0;
  std::optional<double> last_outside;
  bool outside_after = false;
  for (int r = 0; r < run.n; ++r) {
    const double t = log.at(r, log.t);
    double along = 0;  // progress towards the goal, and the error in the same measure
    if (translational) {
      const double s = (log.vec<3>(r, log.pose_p) - p0).dot(u);
      over = std::max(over, (s - L) / L);
      along = (traj.finalPosition() - log.vec<3>(r, log.pose_p)).dot(u);
    }
    if (rotational) {
      const Eigen::AngleAxisd rel(quat(log, r, log.pose_q) * q0.inverse());
      const double s = rel.angle() * rel.axis().dot(axis);
      over = std::max(over, (s - theta) / theta);
      if (!translational) along = theta - s;
    }
    if (t < t_motion_end) continue;
    const double err = translational ? log.vec<3>(r, log.error).norm() : angleOf(log.vec<3>(r, log.error, 3));
    if (err > band) {
      last_outside = t;
      outside_after = true;
    }
    if (std::abs(along) > osc_threshold) {
      const int sg = along > 0 ? 1 : -1;
      if (sign != 0 && sg != sign) ++m.oscillations;
      sign = sg;
    }
  }
  m.overshoot_ratio = std::max(0.0, over);
  if (run.result.completed()) {
    if (!outside_after) m.settling_time_s = 0.0;
    else if (*last_outside < run.t_end - 1e-9) m.settling_time_s = *last_outside - t_motion_end;
  }
}

/// Rest at the end, base travel and tracking, arm posture and motion after the trajectory.
void restAndMotion(const Run& run, SimMetrics& m) {
  const SimLog& log = run.log;
  const Model& model = run.model;
  const int n = run.n, last = run.last;
  for (int r = 0; r < n; ++r) {
    const double t = log.at(r, log.t);
    if (t >= run.t_end - 0.5) m.final_speed = std::max(m.final_speed, log.block(r, log.qd).cwiseAbs().maxCoeff());
  }
  if (model.n_base > 0) m.base_travel_m = (log.vec<2>(last, log.q) - log.vec<2>(0, log.q)).norm();
  const int na = model.armDofs();
  const double t_motion_end = run.traj.endTime();
  int r_motion_end = last;
  for (int r = 0; r < n; ++r)
    if (log.at(r, log.t) >= t_motion_end) {
      r_motion_end = r;
      break;
    }
  for (int r = 0; r < n; ++r) {
    const Eigen::VectorXd qa = log.block(r, log.q).tail(na);
    m.max_posture_deviation_rad =
        std::max(m.max_posture_deviation_rad, (qa - log.block(0, log.q).tail(na)).cwiseAbs().maxCoeff());
  }
  m.arm_motion_after_trajectory_rad =
      (log.block(last, log.q).tail(na) - log.block(r_motion_end, log.q).tail(na)).cwiseAbs().maxCoeff();
  if (model.n_base > 0 && run.sc.controller.mode != Bodies::Arm) {
    double s2 = 0;
    for (int r = 0; r < n; ++r) s2 += (log.vec<3>(r, log.base_cmd) - log.vec<3>(r, log.qd)).squaredNorm();
    m.base_velocity_tracking_rms = std::sqrt(s2 / n);
  }
}

/// Deflection under the first push with a plateau.
void disturbanceDeflection(const Run& run, SimMetrics& m) {
  const SimLog& log = run.log;
  for (const WrenchProfile& w : run.sc.disturbances) {
    if (w.shape != WrenchProfile::Shape::Constant && w.shape != WrenchProfile::Shape::Trapezoid) continue;
    const double a = w.start + w.ramp, b = std::min(w.end - w.ramp, run.t_end);
    if (!(b > a)) continue;
    Vec3 sum = Vec3::Zero();
    int count = 0;
    for (int r = 0; r < run.n; ++r) {
      const double t = log.at(r, log.t);
      if (t >= 0.5 * (a + b) && t <= b) {
        sum += log.vec<3>(r, log.error);
        ++count;
      }
    }
    if (count > 0) m.disturbance_deflection_m = (sum / count).norm();
    break;
  }
}

/// The Safe Motion Unit: the smallest scaling and clock rate, the time some
/// person is within a POI's threshold, and the POIs' speeds there against their limits.
void safetyMetrics(const Run& run, SimMetrics& m) {
  using C = SimLog::PoiColumn;
  const SimLog& log = run.log;
  if (log.safety.size == 0) return;
  const double dt = run.sc.plant.dt;
  const int n_poi = log.poiCount();
  const auto& pois = run.sc.safety.setup.pois;
  m.pois.assign(static_cast<std::size_t>(n_poi), SimMetrics::Poi{});
  for (int i = 0; i < n_poi && i < static_cast<int>(pois.size()); ++i) m.pois[static_cast<std::size_t>(i)].name = pois[i].name;
  for (int r = 0; r < run.n; ++r) {
    m.min_safety_scaling = std::min(m.min_safety_scaling, log.safetyValue(r, SimLog::SafetyColumn::Scaling));
    m.min_time_rate = std::min(m.min_time_rate, log.safetyValue(r, SimLog::SafetyColumn::TimeRate));
    bool near = false;
    for (int i = 0; i < n_poi; ++i) {
      if (log.poiState(r, i) != SimLog::PoiState::WithinThreshold) continue;
      near = true;
      const double v_safe = log.poiValue(r, i, C::VSafe);
      if (!(v_safe > 0)) continue;
      SimMetrics::Poi& p = m.pois[static_cast<std::size_t>(i)];
      const double command = log.poiValue(r, i, C::VCommand) / v_safe, actual = log.poiValue(r, i, C::VActual) / v_safe;
      p.max_command_ratio = std::max(p.max_command_ratio, command);
      p.max_actual_ratio = std::max(p.max_actual_ratio, actual);
      if (actual > 1.0) ++p.violation_steps;
      m.max_poi_command_ratio = std::max(m.max_poi_command_ratio, command);
      m.max_poi_actual_ratio = std::max(m.max_poi_actual_ratio, actual);
    }
    if (near) m.time_within_threshold_s += dt;
  }
  for (const SimMetrics::Poi& p : m.pois) m.safety_violation_steps += p.violation_steps;
}

}  // namespace

/// Contacts with the scenario's obstacles (docs/collision.md).
void contactMetrics(const Run& r, SimMetrics& m) {
  const SimResult& res = r.result;
  if (res.contact_time < 0) return;
  m.contact_time_s = res.contact_time;
  const auto& obstacles = r.sc.obstacles;
  if (res.contact_obstacle >= 0 && res.contact_obstacle < static_cast<int>(obstacles.size())) {
    const Obstacle& o = obstacles[static_cast<std::size_t>(res.contact_obstacle)];
    m.contact_obstacle = o.name;
    if (o.transient_limit > 0) {
      m.transient_limit_n = o.transient_limit;
      m.peak_force_ratio = res.peak_contact_force / o.transient_limit;
    }
  }
  if (res.contact_body >= 0 && res.contact_body < r.model.nv)
    m.contact_link = r.model.body_names[static_cast<std::size_t>(res.contact_body)];
  m.peak_contact_force_n = res.peak_contact_force;
  m.contact_energy_j = res.contact_energy;
  if (res.rest_time >= 0) m.time_to_rest_s = res.rest_time - res.contact_time;
}

SimMetrics computeMetrics(const Simulator& sim, const SimResult& result) {
  SimMetrics m;
  const SimLog& log = sim.log();
  m.real_time_factor = result.wall_seconds > 0 ? result.end_time / result.wall_seconds : 0.0;
  const int n = log.rows();
  if (n == 0) return m;
  const Run run{log, sim.model(), sim.scenario(), sim.trajectory(), result, n, n - 1, log.at(n - 1, log.t)};
  trackingErrors(run, m);
  jointTorques(run, m);
  settlingAndOvershoot(run, m);
  restAndMotion(run, m);
  disturbanceDeflection(run, m);
  safetyMetrics(run, m);
  if (result.collision_time >= 0) {
    m.collision_time_s = result.collision_time;
    const Model& model = sim.model();
    if (result.collision_joint >= 0 && result.collision_joint < model.nv)
      m.collision_link = model.body_names[static_cast<std::size_t>(result.collision_joint)];
    double first = -1;
    for (const WrenchProfile& w : sim.scenario().disturbances)
      if (!w.expected && (first < 0 || w.start < first)) first = w.start;
    // The first real contact (an obstacle) or the first unexpected disturbance, whichever came first.
    if (result.contact_time >= 0 && (first < 0 || result.contact_time < first)) first = result.contact_time;
    if (first >= 0 && result.collision_time >= first) m.detection_delay_ms = 1e3 * (result.collision_time - first);
    else m.false_detection = true;
    m.estimated_force_n = result.collision_wrench.head<3>().norm();
  }
  m.reaction = toString(sim.scenario().reaction.kind);
  if (result.reaction_time >= 0) m.reaction_time_s = result.reaction_time;
  contactMetrics(run, m);
  m.stable = result.completed() && m.final_speed < 0.05;
  return m;
}

}  // namespace omniwbc
