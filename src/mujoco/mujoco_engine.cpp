#include "omniwbc/mujoco/mujoco_engine.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "omniwbc/mujoco/mujoco_messages.hpp"

namespace omniwbc {
namespace {

double yawOf(const mjtNum* q) {  // (w, x, y, z)
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

/// The angle nearest to `previous` that equals `angle` modulo 2 pi (a continuous yaw).
double unwrap(double previous, double angle) {
  return previous + std::remainder(angle - previous, 2 * std::numbers::pi);
}

int need(const mjModel* m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw Error("mecanum MJCF", fmt::format("no {} '{}'", what, name));
  return id;
}

}  // namespace

MjModelHandle loadMjcfText(const std::string& xml, const std::string& name) {
  mujoco::installHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = name + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    throw Error(name, "MuJoCo's virtual file system refused the model");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file.c_str())], xml.data(), xml.size());
  char err[1024] = "";
  MjModelHandle m(mj_loadXML(file.c_str(), vfs.get(), err, sizeof err));
  mj_deleteVFS(vfs.get());
  if (!m) throw Error(name, std::string("MuJoCo could not load the generated MJCF: ") + err);
  return m;
}

MujocoEngine::MujocoEngine(ModelPtr model, const Scenario& scenario)
    : MujocoEngine(modelOf(model, "MujocoEngine"), model, scenario) {}

MujocoEngine::MujocoEngine(const Model& model, ModelPtr owner, const Scenario& scenario)
    : owner_(std::move(owner)), model_(model), cfg_(scenario.mujoco), dt_(scenario.plant.dt),
      divergence_speed_(scenario.plant.divergence_speed),
      odometry_(scenario.mujoco.base_pose == ScenarioMujoco::BasePose::Odometry) {
  command_timeout_ = scenario.plant.base_command_timeout;
  stop_deceleration_ = scenario.plant.base_stop_deceleration;
  if (model.n_base != Model::kBaseDofs) throw Error(scenario.source, "the MuJoCo engine needs a mobile base");
  MecanumMjcfOptions mo = cfg_.model;
  mo.timestep = dt_ / cfg_.substeps;
  mo.obstacles = scenario.obstacles;
  try {
    xml_ = exportMjcfMecanum(model, mo);
  } catch (const Error& e) {
    throw Error(scenario.source + ": mujoco", e.what());
  }
  m_ = loadMjcfText(xml_, model.name);
  bool made = mujoco::guarded([&] { d_.reset(mj_makeData(m_.get())); });
  if (!made || !d_) {
    throw Error(scenario.source + ": mujoco", std::string("mj_makeData failed: ") + mujoco::threadGuard().error);
  }
  const int fj = need(m_.get(), mjOBJ_JOINT, MecanumMjcfNames::kFreeJoint, "joint");
  free_qpos_ = m_->jnt_qposadr[fj];
  free_dof_ = m_->jnt_dofadr[fj];
  for (int i = model.n_base; i < model.nv; ++i) {
    const int j = need(m_.get(), mjOBJ_JOINT, model.joint_names[i], "joint");
    arm_qpos_.push_back(m_->jnt_qposadr[j]);
    arm_dof_.push_back(m_->jnt_dofadr[j]);
    arm_act_.push_back(need(m_.get(), mjOBJ_ACTUATOR, model.joint_names[i], "actuator"));
  }
  for (const MecanumWheel& w : model.wheels) {
    wheel_dof_.push_back(m_->jnt_dofadr[need(m_.get(), mjOBJ_JOINT, w.name, "joint")]);
    wheel_act_.push_back(need(m_.get(), mjOBJ_ACTUATOR, w.name, "actuator"));
    // A motor behind joint damping kv takes kv w_cmd; a velocity actuator takes w_cmd.
    wheel_gain_.push_back(m_->actuator_biastype[wheel_act_.back()] == mjBIAS_NONE ? m_->dof_damping[wheel_dof_.back()]
                                                                                   : 1.0);
  }
  const int chassis = need(m_.get(), mjOBJ_BODY, model.body_names[Model::kChassisBody], "body");
  for (int i = 0; i < model.nv; ++i)
    body_of_.push_back(i <= Model::kChassisBody ? chassis : need(m_.get(), mjOBJ_BODY, model.body_names[i], "body"));
  obstacles_ = scenario.obstacles;
  for (const Obstacle& b : scenario.obstacles) {
    obstacle_body_.push_back(need(m_.get(), mjOBJ_BODY, MecanumMjcfNames::obstacleBody(b.name), "body"));
    obstacle_dof_.push_back(b.kind == Obstacle::Kind::Human
                                ? m_->jnt_dofadr[need(m_.get(), mjOBJ_JOINT, MecanumMjcfNames::obstacleJoint(b.name), "joint")]
                                : -1);
  }
  for (int g = 0; g < m_->ngeom && !obstacles_.empty(); ++g) {
    const int b = m_->geom_bodyid[g], t = m_->geom_type[g];
    const int rb = robotBodyOf(b);
    if (rb >= 0 && (t == mjGEOM_SPHERE || t == mjGEOM_CAPSULE || t == mjGEOM_BOX)) robot_geoms_.push_back({g, b, rb});
  }
  q_ = qd_ = q_odo_ = qd_odo_ = Eigen::VectorXd::Zero(model.nv);
  wheel_speed_ = wheel_watchdog_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.wheels.size()));
}

MujocoEngine::~MujocoEngine() = default;

Eigen::Vector2d MujocoEngine::chassisTilt() const noexcept {
  const mjtNum* q = d_->qpos + free_qpos_ + 3;
  const double roll = std::atan2(2 * (q[0] * q[1] + q[2] * q[3]), 1 - 2 * (q[1] * q[1] + q[2] * q[2]));
  const double s = std::clamp(2 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0);
  return {roll, std::asin(s)};
}

void MujocoEngine::placeBase(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double z,
                             const double* tilt) noexcept {
  mjtNum* p = d_->qpos + free_qpos_;
  p[0] = q[0];
  p[1] = q[1];
  p[2] = z;
  const mjtNum yaw[4] = {std::cos(q[2] / 2), 0, 0, std::sin(q[2] / 2)};
  mju_mulQuat(p + 3, yaw, tilt);
  mjtNum* v = d_->qvel + free_dof_;
  v[0] = qd[0];
  v[1] = qd[1];
  v[2] = v[3] = v[4] = 0;
  v[5] = qd[2];  // the body z axis is the world's while the chassis is level
  for (int j = 0; j < model_.armDofs(); ++j) {
    d_->qpos[arm_qpos_[j]] = q[model_.n_base + j];
    d_->qvel[arm_dof_[j]] = qd[model_.n_base + j];
  }
}

bool MujocoEngine::stepPhysics(int steps) noexcept {
  for (int k = 0; k < steps; ++k) {
    if (!mujoco::guarded([&] { mj_step(m_.get(), d_.get()); })) {
      fault_ = fmt::format("MuJoCo error: {}", mujoco::threadGuard().error);
      return false;
    }
    const long bad = d_->warning[mjWARN_BADQACC].number + d_->warning[mjWARN_BADQVEL].number +
                     d_->warning[mjWARN_BADQPOS].number;
    if (bad > bad_qacc_) {
      bad_qacc_ = bad;
      fault_ = fmt::format("MuJoCo found a bad state and reset it: {}", mujoco::threadGuard().warning);
      return false;
    }
  }
  return true;
}

Status MujocoEngine::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) noexcept {
  if (q.size() != model_.nv || qd.size() != model_.nv) return Status::InvalidSize;
  if (!q.allFinite() || !qd.allFinite()) return Status::NonFinite;
  fault_.clear();
  mj_resetData(m_.get(), d_.get());
  bad_qacc_ = 0;
  wheel_watchdog_.setZero();
  contact_ = human_contact_ = ContactReading{};
  const mjtNum level[4] = {1, 0, 0, 0};
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(model_.nv);
  placeBase(q, still, model_.base_height, level);
  // Settle on the floor with the arm held and the wheels braked.
  const int settle = static_cast<int>(std::lround(cfg_.settle_time / m_->opt.timestep));
  for (int k = 0; k < settle; ++k) {
    if (!stepPhysics(1)) return Status::NonFinite;
    for (int j = 0; j < model_.armDofs(); ++j) {
      d_->qpos[arm_qpos_[j]] = q[model_.n_base + j];
      d_->qvel[arm_dof_[j]] = 0;
    }
  }
  // Keep the settled height and tilt; put the base where the scenario starts.
  const mjtNum* p = d_->qpos + free_qpos_;
  const double z = p[2], settled_yaw = yawOf(p + 3);
  const mjtNum unyaw[4] = {std::cos(-settled_yaw / 2), 0, 0, std::sin(-settled_yaw / 2)};
  mjtNum tilt[4];
  mju_mulQuat(tilt, unyaw, p + 3);
  mju_zero(d_->qvel, m_->nv);
  mju_zero(d_->act, m_->na);
  placeBase(q, qd, z, tilt);
  d_->time = 0;
  if (!mujoco::guarded([&] { mj_forward(m_.get(), d_.get()); })) {
    fault_ = fmt::format("MuJoCo error: {}", mujoco::threadGuard().error);
    return Status::NonFinite;
  }
  q_[2] = q[2];
  readState();
  q_odo_ = q_;
  qd_odo_ = qd_;
  return Status::Ok;
}

int MujocoEngine::robotBodyOf(int b) const noexcept {
  for (; b > 0; b = m_->body_parentid[b]) {
    if (obstacleOf(b) >= 0) return -1;
    for (int i = model_.nv - 1; i >= 0; --i)
      if (body_of_[static_cast<std::size_t>(i)] == b) return std::max(i, static_cast<int>(Model::kChassisBody));
  }
  return -1;
}

namespace {
/// A sphere (centre c, radius r) against a vertical cylinder (axis point a,
/// radius R, half height h): the penetration (> 0: touching), the normal from
/// the cylinder's axis to the sphere (horizontal) and the point on the cylinder.
double sphereIntoCylinder(const Vec3& c, double r, const Vec3& a, double R, double h, Vec3& n, Vec3& p) {
  if (std::abs(c.z() - a.z()) > h) return 0;  // above or below (the flat ends are not modelled)
  Vec3 d(c.x() - a.x(), c.y() - a.y(), 0);
  const double dist = d.norm();
  if (dist < 1e-12) return 0;
  n = d / dist;
  p = a + R * n;
  p.z() = c.z();
  return std::max(0.0, R + r - dist);
}
}  // namespace

// A human body region (sim/obstacle.hpp): the contact spring of ISO/TS 15066
// between the deepest robot shape and the cylinder, F = k delta + c delta-dot (>= 0),
// held over the plant step as body wrenches on both; capsules are checked at 7
// points along their axis (the deepest counts), the chassis shell as its
// rectangle seen from above.
void MujocoEngine::humanContacts() noexcept {
  human_contact_ = ContactReading{};
  double largest = 0;
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    const Obstacle& o = obstacles_[k];
    if (o.kind != Obstacle::Kind::Human) continue;
    const int hb = obstacle_body_[k];
    const Vec3 a(d_->xpos[3 * hb], d_->xpos[3 * hb + 1], d_->xpos[3 * hb + 2]);
    const Vec3 v_h = d_->qvel[obstacle_dof_[k]] * o.axis;
    const double c_damp = 2 * o.damping_ratio * std::sqrt(o.stiffness * o.mass);
    double best_depth = 0;
    Vec3 best_n = Vec3::Zero(), best_p = Vec3::Zero();
    const RobotGeom* best = nullptr;
    for (const RobotGeom& g : robot_geoms_) {
      const mjtNum* x = d_->geom_xpos + 3 * g.geom;
      const mjtNum* R = d_->geom_xmat + 9 * g.geom;
      const mjtNum* size = m_->geom_size + 3 * g.geom;
      const Vec3 centre(x[0], x[1], x[2]);
      double depth = 0;
      Vec3 n = Vec3::Zero(), p = Vec3::Zero();
      switch (m_->geom_type[g.geom]) {
        case mjGEOM_SPHERE: depth = sphereIntoCylinder(centre, size[0], a, o.radius, o.half_height, n, p); break;
        case mjGEOM_CAPSULE: {
          const Vec3 axis(R[2], R[5], R[8]);
          for (int s = 0; s < 7; ++s) {
            Vec3 ns, ps;
            const double e = sphereIntoCylinder(centre + (s / 3.0 - 1.0) * size[1] * axis, size[0], a, o.radius,
                                                o.half_height, ns, ps);
            if (e > depth) {
              depth = e;
              n = ns;
              p = ps;
            }
          }
          break;
        }
        default: {  // a box: the rectangle of its x-y half sizes, seen from above
          if (std::abs(a.z() - centre.z()) > o.half_height + size[2]) break;
          const Vec3 ex(R[0], R[3], 0), ey(R[1], R[4], 0);
          const Vec3 d(a.x() - centre.x(), a.y() - centre.y(), 0);
          const double u = std::clamp(d.dot(ex), -size[0], size[0]), w = std::clamp(d.dot(ey), -size[1], size[1]);
          Vec3 q = centre + u * ex + w * ey;
          q.z() = std::clamp(a.z(), centre.z() - size[2], centre.z() + size[2]);
          Vec3 from_axis(q.x() - a.x(), q.y() - a.y(), 0);
          const double dist = from_axis.norm();
          if (dist < 1e-12) break;  // the axis inside the box: no direction to push
          n = from_axis / dist;
          p = a + o.radius * n;
          p.z() = q.z();
          depth = std::max(0.0, o.radius - dist);
        }
      }
      if (depth > best_depth) {
        best_depth = depth;
        best_n = n;
        best_p = p;
        best = &g;
      }
    }
    // One spring per body region: the deepest robot shape carries it (two
    // shapes pressing the same region do not double its stiffness).
    if (!best) continue;
    const RobotGeom& g = *best;
    const Vec3 &n = best_n, &p = best_p;
    mjtNum v[6];  // the robot body's [angular; linear] velocity at its origin, world axes
    mj_objectVelocity(m_.get(), d_.get(), mjOBJ_BODY, g.body, v, 0);
    const Vec3 r(p.x() - d_->xpos[3 * g.body], p.y() - d_->xpos[3 * g.body + 1], p.z() - d_->xpos[3 * g.body + 2]);
    const Vec3 v_r = Vec3(v[3], v[4], v[5]) + Vec3(v[0], v[1], v[2]).cross(r);
    const double approach = -(v_r - v_h).dot(n);  // > 0: the penetration grows
    // The spring at the step's end, predicted (delta + delta-dot dt): the force is
    // held over the step, and taking it at the step's start overshoots the peak
    // by about omega dt (16 % at 1 ms in the free hit of test_collision_contacts; 1 % so).
    const double F = std::max(0.0, o.stiffness * (best_depth + dt_ * approach) + c_damp * approach);
    if (F <= 0) continue;
    // +F n on the robot at p, -F n on the person; moments about each body's COM.
    for (const auto& [body, sign] : {std::pair{g.body, 1.0}, std::pair{hb, -1.0}}) {
      const Vec3 f = sign * F * n;
      const Vec3 arm(p.x() - d_->xipos[3 * body], p.y() - d_->xipos[3 * body + 1], p.z() - d_->xipos[3 * body + 2]);
      const Vec3 mom = arm.cross(f);
      for (int i = 0; i < 3; ++i) {
        d_->xfrc_applied[6 * body + i] += f[i];
        d_->xfrc_applied[6 * body + 3 + i] += mom[i];
      }
    }
    human_contact_.force += F;
    human_contact_.power += -F * v_r.dot(n);
    if (F > largest) {
      largest = F;
      human_contact_.obstacle = static_cast<int>(k);
      human_contact_.body = g.robot_body;
    }
  }
}

int MujocoEngine::obstacleOf(int body) const noexcept {
  for (std::size_t i = 0; i < obstacle_body_.size(); ++i)
    if (obstacle_body_[i] == body) return static_cast<int>(i);
  return -1;
}

// The robot's contacts with the obstacles: the normal force of each (mj_contactForce,
// contact frame: row 0 the normal, from geom1 to geom2) and its power F_n (v_p . n),
// v_p the robot's velocity at the contact point, n into the obstacle.
void MujocoEngine::readContacts() noexcept {
  contact_ = human_contact_;
  if (obstacle_body_.empty()) return;
  double largest = human_contact_.force;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    const int o1 = obstacleOf(b1), o2 = obstacleOf(b2);
    if ((o1 < 0) == (o2 < 0)) continue;  // robot-floor, robot-robot or obstacle-obstacle
    mjtNum f[6];
    mj_contactForce(m_.get(), d_.get(), i, f);
    const double fn = std::max(0.0, static_cast<double>(f[0]));
    const int robot = o1 < 0 ? b1 : b2, obstacle = o1 < 0 ? o2 : o1;
    mjtNum v[6];  // [angular; linear] at the body's origin, world axes
    mj_objectVelocity(m_.get(), d_.get(), mjOBJ_BODY, robot, v, 0);
    Vec3 r, n;
    for (int k = 0; k < 3; ++k) {
      r[k] = c.pos[k] - d_->xpos[3 * robot + k];
      n[k] = (o1 < 0 ? 1.0 : -1.0) * c.frame[k];  // into the obstacle
    }
    const Vec3 vp = Vec3(v[3], v[4], v[5]) + Vec3(v[0], v[1], v[2]).cross(r);
    contact_.force += fn;
    contact_.power += fn * vp.dot(n);
    if (fn > largest) {
      largest = fn;
      contact_.obstacle = obstacle;
      contact_.body = robotBodyOf(robot);
    }
  }
}

void MujocoEngine::readState() noexcept {
  const mjtNum* p = d_->qpos + free_qpos_;
  const mjtNum* v = d_->qvel + free_dof_;
  q_[0] = p[0];
  q_[1] = p[1];
  q_[2] = unwrap(q_[2], yawOf(p + 3));
  mjtNum w[3];
  mju_rotVecQuat(w, v + 3, p + 3);  // angular velocity: body axes -> S
  qd_[0] = v[0];
  qd_[1] = v[1];
  qd_[2] = w[2];
  for (int j = 0; j < model_.armDofs(); ++j) {
    q_[model_.n_base + j] = d_->qpos[arm_qpos_[j]];
    qd_[model_.n_base + j] = d_->qvel[arm_dof_[j]];
  }
  for (std::size_t i = 0; i < wheel_dof_.size(); ++i) wheel_speed_[static_cast<Eigen::Index>(i)] = d_->qvel[wheel_dof_[i]];
}

Status MujocoEngine::step(const EngineInput& in) noexcept {
  const int nb = model_.n_base;
  if (in.tau.size() != model_.nv) return Status::InvalidSize;
  if (!in.tau.allFinite() || !in.wheel_speeds.allFinite()) return Status::NonFinite;
  const bool wheels = in.wheel_speeds.size() == static_cast<Eigen::Index>(wheel_act_.size());
  // The base command watchdog (PlantConfig::base_command_timeout, the same as
  // the built-in engine's): a stale command is held and slowed to rest, the
  // wheel speeds scaled together (eq. 2.30 is linear: the body twist keeps its
  // direction) so that no axis of the twist slows faster than base_stop_deceleration.
  if (!(in.base_command_age > command_timeout_)) {
    if (wheels) wheel_watchdog_ = in.wheel_speeds;
    else wheel_watchdog_.setZero();
  } else {
    Eigen::Vector3d twist;
    if (bodyTwistFromWheelSpeeds(model_, wheel_watchdog_, twist) != Status::Ok) twist.setZero();
    wheel_watchdog_ *= twist.isZero(0.0) ? 0.0 : baseStopFactor(twist, stop_deceleration_, dt_);
  }
  for (std::size_t i = 0; i < wheel_act_.size(); ++i)
    d_->ctrl[wheel_act_[i]] = wheel_gain_[i] * wheel_watchdog_[static_cast<Eigen::Index>(i)];
  for (int j = 0; j < model_.armDofs(); ++j) d_->ctrl[arm_act_[j]] = in.tau[nb + j];  // ctrlrange clips
  mju_zero(d_->xfrc_applied, 6 * m_->nbody);
  for (std::size_t i = 0; i < in.n_wrenches; ++i) {
    const AppliedWrench& w = in.wrenches[i];
    const int b = body_of_[static_cast<std::size_t>(w.body)];
    // The point in S from MuJoCo's own body pose; the moment about the body's COM.
    mjtNum p[3];
    mju_rotVecMat(p, w.point.data(), d_->xmat + 9 * b);
    for (int k = 0; k < 3; ++k) p[k] += d_->xpos[3 * b + k];
    const Vec3 arm(p[0] - d_->xipos[3 * b], p[1] - d_->xipos[3 * b + 1], p[2] - d_->xipos[3 * b + 2]);
    const Vec3 f = w.wrench.head<3>();
    const Vec3 moment = w.wrench.tail<3>() + arm.cross(f);
    for (int k = 0; k < 3; ++k) {
      d_->xfrc_applied[6 * b + k] += f[k];
      d_->xfrc_applied[6 * b + 3 + k] += moment[k];
    }
  }
  humanContacts();
  if (!stepPhysics(cfg_.substeps)) return Status::NonFinite;
  for (int k = 0; k < m_->nv; ++k)
    if (!std::isfinite(d_->qvel[k]) || !std::isfinite(d_->qacc[k])) {
      fault_ = "MuJoCo's velocity or acceleration is not finite";
      return Status::NonFinite;
    }
  readState();
  readContacts();
  if (qd_.cwiseAbs().maxCoeff() > divergence_speed_) {
    fault_ = fmt::format("a joint speed exceeds plant.divergence_speed = {} in MuJoCo", divergence_speed_);
    return Status::NonFinite;
  }
  if (odometry_) {
    // Dead reckoning from the wheel speeds (eq. 2.30's least-squares inverse).
    Eigen::Vector3d twist;
    if (bodyTwistFromWheelSpeeds(model_, wheel_speed_, twist) != Status::Ok) twist.setZero();  // finite speeds: cannot fail
    qd_odo_.head<3>() = baseRatesFromBodyTwist(q_odo_[2], twist);
    q_odo_.head<3>() += dt_ * qd_odo_.head<3>();
    q_odo_.tail(model_.armDofs()) = q_.tail(model_.armDofs());
    qd_odo_.tail(model_.armDofs()) = qd_.tail(model_.armDofs());
  }
  return Status::Ok;
}

std::unique_ptr<Engine> makeMujocoEngine(const ModelPtr& model, const Scenario& scenario) {
  return std::make_unique<MujocoEngine>(model, scenario);
}

}  // namespace omniwbc
