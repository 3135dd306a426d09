#include "omniwbc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace omniwbc {
namespace {

/// Contacts with the scenario's obstacles (docs/collision.md).
void contactMetrics(const Simulator& sim, const SimResult& res, SimMetrics& m) {
  if (res.contact_time < 0) return;
  m.contact_time_s = res.contact_time;
  const auto& obstacles = sim.scenario().obstacles;
  if (res.contact_obstacle >= 0 && res.contact_obstacle < static_cast<int>(obstacles.size())) {
    const Obstacle& o = obstacles[static_cast<std::size_t>(res.contact_obstacle)];
    m.contact_obstacle = o.name;
    if (o.transient_limit > 0) {
      m.transient_limit_n = o.transient_limit;
      m.peak_force_ratio = res.peak_contact_force / o.transient_limit;
    }
  }
  if (res.contact_body >= 0 && res.contact_body < sim.model().nv)
    m.contact_link = sim.model().body_names[static_cast<std::size_t>(res.contact_body)];
  m.peak_contact_force_n = res.peak_contact_force;
  m.contact_energy_j = res.contact_energy;
  if (res.rest_time >= 0) m.time_to_rest_s = res.rest_time - res.contact_time;
}

}  // namespace

SimMetrics computeMetrics(const Simulator& sim, const SimResult& result) {
  SimMetrics m;
  m.real_time_factor = result.wall_seconds > 0 ? result.end_time / result.wall_seconds : 0.0;
  if (sim.metricsAccumulator().rows() == 0) return m;
  sim.metricsAccumulator().finish(result.completed(), m);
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
  contactMetrics(sim, result, m);
  m.stable = result.completed() && m.final_speed < 0.05;
  return m;
}

}  // namespace omniwbc
