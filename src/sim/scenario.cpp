#include "omniwbc/sim/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {

void decoupleBase(Model& model) {
  if (model.n_base == 0) return;
  Inertia& chassis = model.body_inertia[Model::kChassisBody];
  chassis.com.head<2>().setZero();
  chassis.I_com = Mat3(chassis.I_com.diagonal().asDiagonal());
  for (int b = Model::kChassisBody + 1; b < model.nv; ++b)
    if (model.parent[b] == Model::kChassisBody) model.joint_placement[b].p.head<2>().setZero();
}

Model trueModel(const Model& nominal, const ModelError& e) {
  Model m = nominal;
  if (e.chassis_mass != 0.0 || !e.chassis_com.isZero(0.0)) {
    if (m.n_base == 0) throw Error(nominal.source, "plant.chassis_error: the robot has no chassis (a fixed-base arm)");
    Inertia& c = m.body_inertia[Model::kChassisBody];
    if (!(c.mass + e.chassis_mass > 0.0))
      throw Error(nominal.source, cat("plant.chassis_error.mass ", e.chassis_mass, " kg leaves the chassis (", c.mass,
                                      " kg) without a positive mass"));
    c.mass += e.chassis_mass;
    c.com += e.chassis_com;
  }
  if (e.payload_mass != 0.0) {
    const int f = e.payload_frame >= 0 ? e.payload_frame : m.tool_frame;
    if (f < 0 || f >= static_cast<int>(m.frames.size())) throw Error(nominal.source, "plant.payload: unknown frame");
    if (!(e.payload_mass > 0.0)) throw Error(nominal.source, "plant.payload.mass must be positive");
    const Frame& frame = m.frames[static_cast<std::size_t>(f)];
    Inertia point;
    point.mass = e.payload_mass;
    point.com = frame.placement.act(e.payload_point);  // in the body frame
    Inertia& b = m.body_inertia[static_cast<std::size_t>(frame.body)];
    b = b + point;
  }
  return m;
}

bool faultActive(const std::vector<FaultEvent>& faults, FaultEvent::Kind kind, double t) noexcept {
  for (const FaultEvent& f : faults)
    if (f.kind == kind && f.active(t)) return true;
  return false;
}

const char* toString(EngineKind engine) noexcept { return engine == EngineKind::Mujoco ? "mujoco" : "builtin"; }

Scenario forEngine(Scenario s, EngineKind engine) {
  s.engine = engine;
  if (engine == EngineKind::Mujoco) {
    if (!s.base_rate_given)
      s.controller.base_decimation = std::max(1, static_cast<int>(std::lround(s.controller_rate_hz / s.mujoco.base_rate_hz)));
    // The base collision detector's model of the velocity loop: MuJoCo's wheel servos.
    if (!s.base_time_constant_given) s.controller.observer.base_time_constant = s.mujoco.model.wheel_time_constant;
  }
  return s;
}

}  // namespace omniwbc
