#include "sim_engine.hpp"

#include "omniwbc/core/error.hpp"
#include "omniwbc/sim/builtin_engine.hpp"
#ifdef OMNIWBC_HAS_MUJOCO
#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "omniwbc/mujoco/mujoco_messages.hpp"
#endif

namespace omniwbc::ros_adapter {

SimEngine::SimEngine(const std::string& kind, const Scenario& scenario) : model_(scenario.model) {
  if (!model_) throw Error(scenario.source, "the scenario has no model");
  const Model& m = *model_;
  if (kind == "builtin") {
    engine_ = std::make_unique<BuiltinEngine>(model_, scenario.plant);
    return;
  }
  if (kind != "mujoco") throw Error("~engine", "must be builtin or mujoco, got '" + kind + "'");
#ifdef OMNIWBC_HAS_MUJOCO
  // As `omniwbc sim --engine mujoco`: the scenario's mujoco section (rollers,
  // friction, wheel servos, integrator, substeps, settle time, base pose).
  Scenario s = forEngine(scenario, EngineKind::Mujoco);
  s.mujoco.frames = false;
  s.mujoco.video = false;
  auto mj = std::make_unique<MujocoEngine>(model_, s);
  const mjModel* mm = mj->mjModelPtr();
  for (int i = m.n_base; i < m.nv; ++i) {
    const int j = mj_name2id(mm, mjOBJ_JOINT, m.joint_names[static_cast<std::size_t>(i)].c_str());
    arm_dof_.push_back(j < 0 ? -1 : mm->jnt_dofadr[j]);
  }
  for (const Frame& f : m.frames) frame_site_.push_back(mj_name2id(mm, mjOBJ_SITE, f.name.c_str()));
  warnings_seen_ = mujoco::threadGuard().warnings;
  engine_ = std::move(mj);
  mujoco_ = true;
#else
  (void)m;
  throw Error("~engine mujoco", "this omniwbc was built without MuJoCo (OMNIWBC_WITH_MUJOCO=OFF)");
#endif
}

SimEngine::~SimEngine() = default;

void SimEngine::appliedArmTorques(std::vector<double>& out) const {
  const Model& m = *model_;
  out.assign(static_cast<std::size_t>(m.armDofs()), 0.0);
#ifdef OMNIWBC_HAS_MUJOCO
  if (mujoco_) {
    const mjData* d = static_cast<const MujocoEngine&>(*engine_).mjDataPtr();
    for (std::size_t j = 0; j < out.size(); ++j)
      if (arm_dof_[j] >= 0) out[j] = d->qfrc_actuator[arm_dof_[j]];
    return;
  }
#endif
  const Eigen::VectorXd& tau = static_cast<const BuiltinEngine&>(*engine_).plant().appliedTorque();
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = tau[m.n_base + static_cast<int>(j)];
}

bool SimEngine::enginePose(int frame, SE3& X) const {
#ifdef OMNIWBC_HAS_MUJOCO
  if (!mujoco_ || frame < 0 || frame >= static_cast<int>(frame_site_.size())) return false;
  const int s = frame_site_[static_cast<std::size_t>(frame)];
  if (s < 0) return false;
  const mjData* d = static_cast<const MujocoEngine&>(*engine_).mjDataPtr();
  for (int r = 0; r < 3; ++r) {
    X.p[r] = d->site_xpos[3 * s + r];
    for (int c = 0; c < 3; ++c) X.R(r, c) = d->site_xmat[9 * s + 3 * r + c];
  }
  return true;
#else
  (void)frame;
  (void)X;
  return false;
#endif
}

long SimEngine::newWarnings(std::string& last) {
#ifdef OMNIWBC_HAS_MUJOCO
  if (mujoco_) {
    const mujoco::Guard& g = mujoco::threadGuard();
    const long n = g.warnings - warnings_seen_;
    warnings_seen_ = g.warnings;
    if (n > 0) last = g.warning;
    return n;
  }
#endif
  (void)last;
  return 0;
}

}  // namespace omniwbc::ros_adapter
