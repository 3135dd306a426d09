#include "omniwbc/sim/scenario.hpp"

#include <algorithm>
#include <cmath>

namespace omniwbc {

void decoupleBase(Model& model) {
  if (model.n_base == 0) return;
  Inertia& chassis = model.body_inertia[Model::kChassisBody];
  chassis.com.head<2>().setZero();
  chassis.I_com = Mat3(chassis.I_com.diagonal().asDiagonal());
  for (int b = Model::kChassisBody + 1; b < model.nv; ++b)
    if (model.parent[b] == Model::kChassisBody) model.joint_placement[b].p.head<2>().setZero();
}

const char* toString(EngineKind engine) noexcept { return engine == EngineKind::Mujoco ? "mujoco" : "builtin"; }

Scenario forEngine(Scenario s, EngineKind engine) {
  s.engine = engine;
  if (engine == EngineKind::Mujoco) {
    if (!s.base_rate_given)
      s.controller.base_decimation = std::max(1, static_cast<int>(std::lround(s.controller_rate_hz / s.mujoco.base_rate_hz)));
  }
  return s;
}

}  // namespace omniwbc
