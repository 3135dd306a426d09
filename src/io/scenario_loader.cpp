// Reading scenario files (docs/scenario-format.md), strictly: every key is
// known, every number finite and in range, every name resolved on the robot.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "yaml_reader.hpp"
#include "safety_reader.hpp"
#include "scenario_tree_reader.hpp"
#include "sweep_reader.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/safety/safety_curves.hpp"

namespace omniwbc {
namespace {

using detail::YamlReader;

/// Variants: maps merge key by key, anything else replaces.
YAML::Node merged(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    out[k] = out[k].IsDefined() ? merged(out[k], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

class ScenarioReader final : public detail::ScenarioTreeReader {
 public:
  ScenarioReader(const YamlReader& r, std::string base_dir) : r_(r), base_dir_(std::move(base_dir)) {}

  Scenario read(const YAML::Node& root, const std::string& name, const std::string& variant) override {
    r_.allowOnly(root, "", {"name", "description", "robot", "decouple_base", "duration", "start", "controller",
                            "plant", "trajectory", "disturbances", "sensors", "safety", "outputs", "mujoco", "variants",
                            "sweep", "obstacles", "faults"});
    Scenario s;
    s.name = name;
    s.variant = variant;
    s.source = r_.source();
    if (root["description"]) s.description = r_.text(root["description"], "description");
    if (root["robot"]) {
      const std::string robot = r_.text(root["robot"], "robot");
      if (robot != "default") {
        const std::filesystem::path p(robot);
        s.robot_path = p.is_absolute() ? robot : (std::filesystem::path(base_dir_) / p).lexically_normal().string();
      }
    }
    if (root["decouple_base"]) s.decouple_base = flag(root["decouple_base"], "decouple_base");
    s.model = robotModel(root, s.robot_path, s.decouple_base);
    const Model& model = *s.model;
    s.duration = r_.positive(r_.require(root, "duration", ""), "duration");
    readStart(r_.require(root, "start", ""), model, s);
    readPlant(root["plant"], s);
    readModelError(root["plant"], model, s);
    readController(r_.require(root, "controller", ""), model, s);
    // The base command watchdog must not fire between two controller cycles.
    if (!(s.plant.base_command_timeout > 1.0 / s.controller_rate_hz)) {
      const YAML::Node p = root["plant"], t = p ? p["base_command_timeout"] : YAML::Node();
      r_.fail(t ? t : root["controller"], t ? "plant.base_command_timeout" : "controller.rate_hz",
              fmt::format("plant.base_command_timeout = {} s must be longer than the controller period {} s",
                          s.plant.base_command_timeout, 1.0 / s.controller_rate_hz));
    }
    if (!s.base_time_constant_given) s.controller.observer.base_time_constant = s.plant.base_time_constant;
    if (root["trajectory"]) readTrajectory(root["trajectory"], s);
    if (root["disturbances"]) readDisturbances(root["disturbances"], model, s);
    if (root["obstacles"]) readObstacles(root["obstacles"], s);
    if (root["sensors"]) readSensors(root["sensors"], s);
    if (root["safety"]) readSafety(root["safety"], model, s);
    if (root["outputs"]) readOutputs(root["outputs"], s);
    if (root["mujoco"]) readMujoco(root["mujoco"], s);
    if (root["faults"]) readFaults(root["faults"], model, s);
    try {
      s.controller = completeConfig(model, s.controller);
    } catch (const Error& e) {
      r_.fail(root["controller"], "controller", e.what());
    }
    return s;
  }

 private:
  /// Each (robot file, decouple_base) is loaded once for all the variants.
  ModelPtr robotModel(const YAML::Node& root, const std::string& path, bool decouple) {
    for (const auto& [p, d, m] : models_)
      if (p == path && d == decouple) return m;
    try {
      Scenario probe;
      probe.robot_path = path;
      probe.decouple_base = decouple;
      models_.emplace_back(path, decouple, scenarioModel(probe));
    } catch (const Error& e) {
      r_.fail(root["robot"], "robot", e.what());
    }
    return std::get<2>(models_.back());
  }
  std::vector<std::tuple<std::string, bool, ModelPtr>> models_;

  bool flag(const YAML::Node& n, const std::string& path) const { return r_.boolean(n, path); }
  /// controller.observer.detection.reaction: a name (none | stop | reflex | retract)
  /// or a map {kind, stop_rate, stiffness_floor, damping: [N s/m, N m s/rad],
  /// max_speed, distance, time, min_force, base_back_off, base_back_off_speed} (docs/collision.md).
  void readReaction(const YAML::Node& n, const std::string& path, CollisionReactionConfig& c) const {
    using K = CollisionReactionConfig::Kind;
    const auto kind = [&](const YAML::Node& k, const std::string& p) {
      return r_.choice<K>(k, p, {{"none", K::None}, {"stop", K::Stop}, {"reflex", K::Reflex}, {"retract", K::Retract}});
    };
    if (n.IsScalar()) {
      c.kind = kind(n, path);
      return;
    }
    r_.requireMap(n, path);
    r_.allowOnly(n, path, {"kind", "stop_rate", "stiffness_floor", "damping", "max_speed", "distance", "time", "min_force",
                           "base_back_off", "base_back_off_speed"});
    c.kind = kind(r_.require(n, "kind", path), path + ".kind");
    if (n["stop_rate"]) c.stop_rate = r_.positive(n["stop_rate"], path + ".stop_rate");
    if (n["stiffness_floor"]) c.stiffness_floor = r_.inRange(n["stiffness_floor"], path + ".stiffness_floor", 0, 1, "(]");
    if (const YAML::Node dn = n["damping"]) {
      const Eigen::VectorXd dv = vector(dn, path + ".damping", 2);
      for (int i = 0; i < 2; ++i)
        if (!(dv[i] > 0)) r_.fail(dn[static_cast<std::size_t>(i)], fmt::format("{}.damping[{}]", path, i), "must be positive");
      c.reflex_damping = dv;
    }
    if (n["max_speed"]) c.max_speed = r_.positive(n["max_speed"], path + ".max_speed");
    if (n["distance"]) c.retract_distance = r_.inRange(n["distance"], path + ".distance", 0, 1);
    if (n["time"]) c.retract_time = r_.positive(n["time"], path + ".time");
    if (n["min_force"]) c.min_force = r_.nonNegative(n["min_force"], path + ".min_force");
    if (n["base_back_off"]) c.base_back_off = r_.inRange(n["base_back_off"], path + ".base_back_off", 0, 1);
    if (n["base_back_off_speed"])
      c.base_back_off_speed = r_.positive(n["base_back_off_speed"], path + ".base_back_off_speed");
    try {
      checkReactionConfig(c);
    } catch (const Error& e) {
      r_.fail(n, path, e.what());
    }
  }

  Eigen::VectorXd vector(const YAML::Node& n, const std::string& path, int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size)
      r_.fail(n, path, fmt::format("must be a list of {} numbers", size));
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = r_.number(n[i], fmt::format("{}[{}]", path, i));
    return v;
  }
  /// A scalar (all entries) or a list of `size`.
  Eigen::VectorXd vectorOrScalar(const YAML::Node& n, const std::string& path, int size) const {
    if (n.IsScalar()) return Eigen::VectorXd::Constant(size, r_.number(n, path));
    return vector(n, path, size);
  }
  int frameOf(const Model& m, const YAML::Node& n, const std::string& path) const {
    const std::string name = r_.text(n, path);
    const int f = m.frameId(name);
    if (f < 0) r_.fail(n, path, "unknown frame '" + name + "' (the robot has: " + m.frameNames() + ")");
    return f;
  }

  void readStart(const YAML::Node& n, const Model& m, Scenario& s) const {
    r_.allowOnly(n, "start", {"q", "qd"});
    s.q0 = vector(r_.require(n, "q", "start"), "start.q", m.nv);
    s.qd0 = n["qd"] ? vector(n["qd"], "start.qd", m.nv) : Eigen::VectorXd::Zero(m.nv);
    for (int j = m.n_base; j < m.nv; ++j)
      if (s.q0[j] < m.limits[j].q_min || s.q0[j] > m.limits[j].q_max)
        r_.fail(n["q"][j], fmt::format("start.q[{}]", j),
                fmt::format("{} is outside the limits [{}, {}] of joint '{}'", s.q0[j], m.limits[j].q_min,
                            m.limits[j].q_max, m.joint_names[j]));
  }

  void readPlant(const YAML::Node& n, Scenario& s) const {
    if (!n) return;
    r_.allowOnly(n, "plant", {"dt", "base_drive", "base_time_constant", "torque_limits", "velocity_limits",
                              "divergence_speed", "chassis_error", "payload", "base_command_timeout",
                              "base_stop_deceleration"});
    PlantConfig& p = s.plant;
    if (n["dt"]) p.dt = r_.positive(n["dt"], "plant.dt");
    if (p.dt > 0.01) r_.fail(n["dt"], "plant.dt", "must be at most 0.01 s");
    if (n["base_drive"])
      p.base_drive = r_.choice<BaseDrive>(n["base_drive"], "plant.base_drive",
                                          {{"velocity", BaseDrive::Velocity},
                                           {"torque", BaseDrive::Torque},
                                           {"locked", BaseDrive::Locked}});
    if (n["base_time_constant"]) p.base_time_constant = r_.positive(n["base_time_constant"], "plant.base_time_constant");
    if (n["torque_limits"]) p.torque_limits = flag(n["torque_limits"], "plant.torque_limits");
    if (n["velocity_limits"]) p.velocity_limits = flag(n["velocity_limits"], "plant.velocity_limits");
    if (n["divergence_speed"]) p.divergence_speed = r_.positive(n["divergence_speed"], "plant.divergence_speed");
    // The base command watchdog (docs/reliability.md, "Faults in the loop").
    if (n["base_command_timeout"])
      p.base_command_timeout = r_.inRange(n["base_command_timeout"], "plant.base_command_timeout", 0, 1e3, "(]");
    if (const YAML::Node d = n["base_stop_deceleration"]) {
      const Eigen::VectorXd a = vector(d, "plant.base_stop_deceleration", 3);
      for (int i = 0; i < 3; ++i)
        if (!(a[i] > 0) || a[i] > 1e3)
          r_.fail(d[static_cast<std::size_t>(i)], fmt::format("plant.base_stop_deceleration[{}]", i),
                  "must be in (0, 1000] (m/s^2, m/s^2, rad/s^2)");
      p.base_stop_deceleration = a;
    }
  }

  /// A coordinate of q by its joint name or its index.
  int coordinateOf(const Model& m, const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar()) {
      const std::string name = n.as<std::string>();
      for (int i = 0; i < m.nv; ++i)
        if (m.joint_names[static_cast<std::size_t>(i)] == name) return i;
      if (name.empty() || (!std::isdigit(static_cast<unsigned char>(name[0])) && name[0] != '-' && name[0] != '+')) {
        std::string names;
        for (const std::string& j : m.joint_names) names += (names.empty() ? "" : ", ") + j;
        r_.fail(n, path, "unknown joint '" + name + "' (the robot has: " + names + ")");
      }
    }
    return r_.wholeNumber(n, path, 0, m.nv - 1);
  }

  /// faults: the faults in the loop (docs/scenario-format.md; reactions in docs/reliability.md).
  void readFaults(const YAML::Node& n, const Model& m, Scenario& s) const {
    using K = FaultEvent::Kind;
    r_.requireSequence(n, "faults");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = fmt::format("faults[{}]", i);
      const YAML::Node f = n[i];
      r_.requireMap(f, path);
      FaultEvent e;
      e.kind = r_.choice<K>(r_.require(f, "kind", path), path + ".kind",
                            {{"dropout", K::Dropout},
                             {"frozen_odometry", K::FrozenOdometry},
                             {"spike", K::Spike},
                             {"base_command_loss", K::BaseCommandLoss},
                             {"torque_bias", K::TorqueBias}});
      switch (e.kind) {
        case K::Dropout: r_.allowOnly(f, path, {"kind", "start", "duration", "signals"}); break;
        case K::FrozenOdometry:
        case K::BaseCommandLoss: r_.allowOnly(f, path, {"kind", "start", "duration"}); break;
        case K::Spike: r_.allowOnly(f, path, {"kind", "start", "duration", "joint", "q", "qd", "period"}); break;
        case K::TorqueBias: r_.allowOnly(f, path, {"kind", "start", "duration", "joint", "value", "bias"}); break;
      }
      e.start = r_.inRange(r_.require(f, "start", path), path + ".start", 0, 1e6);
      // A single spike lasts one plant step; every other fault (and a periodic spike) needs its duration.
      const bool needs_duration = e.kind != K::Spike || f["period"];
      if (needs_duration || f["duration"])
        e.duration = r_.inRange(r_.require(f, "duration", path), path + ".duration", 0, 1e6, "(]");
      if ((e.kind == K::FrozenOdometry || e.kind == K::BaseCommandLoss) && m.n_base == 0)
        r_.fail(f["kind"], path + ".kind", "the robot has no mobile base");
      if (e.kind == K::Dropout && f["signals"]) {
        const YAML::Node sig = f["signals"];
        if (!sig.IsSequence() || sig.size() == 0 || sig.size() > 2)
          r_.fail(sig, path + ".signals", "must list q, qd or both");
        e.q = e.qd = false;
        for (std::size_t k = 0; k < sig.size(); ++k) {
          const std::string pk = fmt::format("{}.signals[{}]", path, k);
          bool& flag = r_.choice<int>(sig[k], pk, {{"q", 0}, {"qd", 1}}) == 0 ? e.q : e.qd;
          if (flag) r_.fail(sig[k], pk, "is listed twice");
          flag = true;
        }
      }
      if (e.kind == K::Spike) {
        e.joint = coordinateOf(m, r_.require(f, "joint", path), path + ".joint");
        if (!f["q"] && !f["qd"]) r_.fail(f, path, "a spike needs q, qd or both (its magnitude)");
        if (f["q"]) e.spike_q = r_.number(f["q"], path + ".q");
        if (f["qd"]) e.spike_qd = r_.number(f["qd"], path + ".qd");
        if (f["period"]) {
          e.period = r_.inRange(f["period"], path + ".period", s.plant.dt, 1e6);
          if (e.period > e.duration) r_.fail(f["period"], path + ".period", "must not exceed the duration");
        }
      }
      if (e.kind == K::TorqueBias) {
        constexpr double kMaxBias = 1e4;  // N m
        e.bias = Eigen::VectorXd::Zero(m.nv);
        if (f["bias"] && (f["joint"] || f["value"])) r_.fail(f, path, "give bias (a list) or joint and value, not both");
        if (f["bias"]) {
          const YAML::Node b = f["bias"];
          if (!b.IsSequence() || static_cast<int>(b.size()) != m.armDofs())
            r_.fail(b, path + ".bias", fmt::format("must be a list of {} numbers (N m per arm joint)", m.armDofs()));
          for (int j = 0; j < m.armDofs(); ++j)
            e.bias[m.n_base + j] = r_.bounded(b[static_cast<std::size_t>(j)], fmt::format("{}.bias[{}]", path, j), kMaxBias, "N m");
        } else {
          const int j = coordinateOf(m, r_.require(f, "joint", path), path + ".joint");
          if (j < m.n_base) r_.fail(f["joint"], path + ".joint", "must be an arm joint (the torque sensors are the arm's)");
          e.bias[j] = r_.bounded(r_.require(f, "value", path), path + ".value", kMaxBias, "N m");
        }
      }
      s.faults.push_back(e);
    }
  }

  /// The true robot against the file's (ModelError): plant.chassis_error and plant.payload.
  void readModelError(const YAML::Node& n, const Model& m, Scenario& s) const {
    if (!n) return;
    ModelError& e = s.model_error;
    if (const YAML::Node c = n["chassis_error"]) {
      r_.allowOnly(c, "plant.chassis_error", {"mass", "com"});
      if (m.n_base == 0) r_.fail(c, "plant.chassis_error", "the robot has no chassis (a fixed-base arm)");
      const double m0 = m.body_inertia[Model::kChassisBody].mass;
      if (c["mass"]) {
        e.chassis_mass = r_.bounded(c["mass"], "plant.chassis_error.mass", YamlReader::kMaxMass, "kg");
        if (!(m0 + e.chassis_mass > 0.0))
          r_.fail(c["mass"], "plant.chassis_error.mass",
                  fmt::format("{} kg leaves the chassis ({} kg) without a positive mass", e.chassis_mass, m0));
      }
      if (c["com"]) e.chassis_com = r_.position(c["com"], "plant.chassis_error.com");
    }
    if (const YAML::Node p = n["payload"]) {
      r_.allowOnly(p, "plant.payload", {"mass", "frame", "point"});
      e.payload_mass = r_.nonNegative(r_.require(p, "mass", "plant.payload"), "plant.payload.mass");
      if (e.payload_mass > YamlReader::kMaxMass) r_.fail(p["mass"], "plant.payload.mass", "must be at most 1e6 kg");
      e.payload_frame = p["frame"] ? frameOf(m, p["frame"], "plant.payload.frame") : m.tool_frame;
      if (p["point"]) e.payload_point = r_.position(p["point"], "plant.payload.point");
    }
  }

  void readController(const YAML::Node& n, const Model& m, Scenario& s) const {
    r_.allowOnly(n, "controller", {"mode", "frame", "rate_hz", "stiffness", "damping_ratio", "damping_design",
                                   "feed_forward", "posture", "inertia_shaping", "base", "arm_interface",
                                   "limits", "singularity_damping", "observer"});
    ControllerConfig& c = s.controller;
    c.mode = r_.choice<Bodies>(r_.require(n, "mode", "controller"), "controller.mode",
                               {{"base", Bodies::Base}, {"arm", Bodies::Arm}, {"whole", Bodies::Whole}});
    if (n["frame"]) c.frame = frameOf(m, n["frame"], "controller.frame");
    if (n["rate_hz"]) s.controller_rate_hz = r_.positive(n["rate_hz"], "controller.rate_hz");
    r_.decimation(n["rate_hz"], "controller.rate_hz", s.controller_rate_hz, s.plant.dt,
                  "must divide the plant rate 1/plant.dt into whole steps");
    c.dt = 1.0 / s.controller_rate_hz;
    if (n["stiffness"]) {
      const YAML::Node k = n["stiffness"];
      if (k.IsSequence() && k.size() == 36) {
        const Eigen::VectorXd v = vector(k, "controller.stiffness", 36);
        c.impedance.K = Eigen::Map<const Mat6>(v.data()).transpose();
      } else {
        c.impedance.K = vector(k, "controller.stiffness", 6).asDiagonal();
      }
    }
    if (n["damping_ratio"]) c.impedance.xi = vectorOrScalar(n["damping_ratio"], "controller.damping_ratio", 6);
    if (n["damping_design"])
      c.impedance.design = r_.choice<DampingDesign>(n["damping_design"], "controller.damping_design",
                                                    {{"factorization", DampingDesign::Factorization},
                                                     {"double_diagonalization", DampingDesign::DoubleDiagonalization}});
    if (n["feed_forward"]) c.feed_forward = flag(n["feed_forward"], "controller.feed_forward");
    if (n["singularity_damping"]) c.task_space.damping = r_.nonNegative(n["singularity_damping"], "controller.singularity_damping");
    if (const YAML::Node p = n["posture"]) {
      r_.allowOnly(p, "controller.posture", {"enabled", "q", "kp", "kd", "base_follows_task"});
      if (p["base_follows_task"]) c.posture.base_follows_task = flag(p["base_follows_task"], "controller.posture.base_follows_task");
      if (p["enabled"]) c.posture.enabled = flag(p["enabled"], "controller.posture.enabled");
      if (p["q"]) c.posture.q_desired = vector(p["q"], "controller.posture.q", m.nv);
      // Neither gain given: whole-body mode takes the library's defaults
      // (applyDefaultPostureGains) with the base following the task unless the
      // file says otherwise; the other modes none.
      if (c.mode == Bodies::Whole && !p["kp"] && !p["kd"] && p["base_follows_task"] &&
          !c.posture.base_follows_task)
        r_.fail(p["base_follows_task"], "controller.posture.base_follows_task",
                "false needs posture gains (kp, kd): the defaults follow the task with the base (docs/control.md)");
      if (p["kp"] || p["kd"] || c.mode != Bodies::Whole) {
        c.posture.kp = p["kp"] ? vector(p["kp"], "controller.posture.kp", m.nv) : Eigen::VectorXd::Zero(m.nv);
        c.posture.kd = p["kd"] ? vector(p["kd"], "controller.posture.kd", m.nv) : Eigen::VectorXd::Zero(m.nv);
      }
    } else {
      // Whole-body mode: the default posture task, the base following the task.
      c.posture.enabled = c.mode == Bodies::Whole;
      c.posture.base_follows_task = c.mode == Bodies::Whole && m.n_base > 0;
    }
    if (c.mode == Bodies::Base && m.armDofs() > 0 &&
        (c.posture.kp.size() != m.nv || c.posture.kp.tail(m.armDofs()).minCoeff() <= 0))
      r_.fail(n["posture"] ? n["posture"] : n, "controller.posture.kp",
              "base mode holds the arm with a joint PD: give a positive stiffness for every arm joint");
    if (const YAML::Node sh = n["inertia_shaping"]) {
      r_.allowOnly(sh, "controller.inertia_shaping", {"enabled", "inertia"});
      if (sh["enabled"]) c.shaping.enabled = flag(sh["enabled"], "controller.inertia_shaping.enabled");
      if (sh["inertia"]) c.shaping.Lambda_d = vector(sh["inertia"], "controller.inertia_shaping.inertia", 6).asDiagonal();
    }
    if (const YAML::Node b = n["base"]) {
      r_.allowOnly(b, "controller.base", {"v_max", "a_max", "lead_max", "virtual_damping", "rate_hz"});
      if (b["v_max"]) c.base_limits.v_max = vector(b["v_max"], "controller.base.v_max", 3);
      if (b["a_max"]) c.base_limits.a_max = vector(b["a_max"], "controller.base.a_max", 3);
      if (const YAML::Node lm = b["lead_max"]) {
        const Eigen::VectorXd v = vector(lm, "controller.base.lead_max", 2);
        for (int i = 0; i < 2; ++i)
          if (!(v[i] > 0)) r_.fail(lm[static_cast<std::size_t>(i)], fmt::format("controller.base.lead_max[{}]", i), "must be positive");
        c.base_limits.lead_max = v;
      }
      if (b["virtual_damping"]) c.base_virtual_damping = vector(b["virtual_damping"], "controller.base.virtual_damping", 3);
      if (b["rate_hz"]) {
        const double rate = r_.positive(b["rate_hz"], "controller.base.rate_hz");
        c.base_decimation = r_.decimation(b["rate_hz"], "controller.base.rate_hz", rate, c.dt,
                                          "must divide controller.rate_hz into whole cycles");
        s.base_rate_given = true;
      }
    }
    if (const YAML::Node o = n["observer"]) {  // the momentum observer (docs/control.md)
      r_.allowOnly(o, "controller.observer", {"enabled", "gain", "feed_base", "wrench_damping", "detection"});
      c.observer.enabled = o["enabled"] ? flag(o["enabled"], "controller.observer.enabled") : true;
      if (o["gain"]) c.observer.gain = r_.positive(o["gain"], "controller.observer.gain");
      if (o["feed_base"]) c.observer.feed_base = flag(o["feed_base"], "controller.observer.feed_base");
      if (o["wrench_damping"])
        c.observer.wrench_damping = r_.nonNegative(o["wrench_damping"], "controller.observer.wrench_damping");
      if (const YAML::Node d = o["detection"]) {  // collision detection and the simulator's reaction
        const std::string dp = "controller.observer.detection";
        r_.allowOnly(d, dp, {"enabled", "threshold", "hold", "reaction", "stop_rate", "base_threshold", "base_time_constant"});
        if (d["base_threshold"]) c.observer.base_threshold = r_.nonNegative(d["base_threshold"], dp + ".base_threshold");
        if (d["base_time_constant"]) {
          c.observer.base_time_constant = r_.positive(d["base_time_constant"], dp + ".base_time_constant");
          s.base_time_constant_given = true;
        }
        c.observer.detection = d["enabled"] ? flag(d["enabled"], dp + ".enabled") : true;
        if (const YAML::Node t = d["threshold"]) {
          if (t.IsScalar()) c.observer.detection_threshold = r_.positive(t, dp + ".threshold");
          else c.observer.thresholds = vector(t, dp + ".threshold", m.armDofs());
          for (Eigen::Index i = 0; i < c.observer.thresholds.size(); ++i)
            if (!(c.observer.thresholds[i] > 0)) r_.fail(t[static_cast<std::size_t>(i)], fmt::format("{}.threshold[{}]", dp, i), "must be positive (N m)");
        }
        if (d["hold"]) c.observer.detection_hold = r_.wholeNumber(d["hold"], dp + ".hold", 1, 1000);
        if (const YAML::Node rn = d["reaction"]) readReaction(rn, dp + ".reaction", s.reaction);
        if (d["stop_rate"]) s.reaction.stop_rate = r_.positive(d["stop_rate"], dp + ".stop_rate");
      }
    }
    if (n["arm_interface"])
      c.arm_interface = r_.choice<ArmInterface>(n["arm_interface"], "controller.arm_interface",
                                                {{"torque", ArmInterface::Torque},
                                                 {"velocity", ArmInterface::Velocity},
                                                 {"position", ArmInterface::Position}});
    if (const YAML::Node l = n["limits"]) {
      r_.allowOnly(l, "controller.limits", {"torque", "torque_rate"});
      if (l["torque"]) c.limit_torque = flag(l["torque"], "controller.limits.torque");
      if (l["torque_rate"]) c.limit_torque_rate = flag(l["torque_rate"], "controller.limits.torque_rate");
    }
  }

  void readTrajectory(const YAML::Node& n, Scenario& s) const {
    r_.allowOnly(n, "trajectory", {"start", "duration_policy", "segments"});
    if (n["start"]) s.trajectory_start = r_.nonNegative(n["start"], "trajectory.start");
    const DurationPolicy default_policy =
        n["duration_policy"] ? durationPolicy(n["duration_policy"], "trajectory.duration_policy") : DurationPolicy::Refuse;
    const YAML::Node segs = r_.require(n, "segments", "trajectory");
    r_.requireSequence(segs, "trajectory.segments");
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const std::string path = fmt::format("trajectory.segments[{}]", i);
      const YAML::Node g = segs[i];
      r_.allowOnly(g, path,
                   {"offset", "rotation", "law", "duration", "accel_fraction", "limits", "duration_policy", "pause"});
      TrajectorySegment seg;
      if (g["offset"]) seg.offset = r_.vec3(g["offset"], path + ".offset");
      if (const YAML::Node rot = g["rotation"]) {
        r_.allowOnly(rot, path + ".rotation", {"axis", "angle"});
        seg.axis = rot["axis"] ? r_.vec3(rot["axis"], path + ".rotation.axis") : Vec3::UnitZ();
        if (seg.axis.norm() < 1e-9) r_.fail(rot["axis"], path + ".rotation.axis", "must not be zero");
        seg.axis.normalize();
        seg.angle = r_.number(r_.require(rot, "angle", path + ".rotation"), path + ".rotation.angle");
        if (std::abs(seg.angle) >= M_PI)
          r_.fail(rot["angle"], path + ".rotation.angle", "must be less than pi in magnitude (split the turn)");
      }
      if (g["law"])
        seg.law = r_.choice<TrajectorySegment::Law>(g["law"], path + ".law",
                                                    {{"trapezoid", TrajectorySegment::Law::Trapezoid},
                                                     {"quintic", TrajectorySegment::Law::Quintic},
                                                     {"step", TrajectorySegment::Law::Step}});
      if (g["duration"]) seg.duration = r_.nonNegative(g["duration"], path + ".duration");
      if (g["accel_fraction"])
        seg.accel_fraction = r_.inRange(g["accel_fraction"], path + ".accel_fraction", 0, 0.5, "(]");
      // The limits the segment gives; an explicit duration is checked against these
      // (the defaults only time a segment without a duration).
      constexpr double inf = std::numeric_limits<double>::infinity();
      PathLimits given{inf, inf, inf, inf};
      if (const YAML::Node l = g["limits"]) {
        const std::string lp = path + ".limits";
        r_.allowOnly(l, lp, {"v_max", "a_max", "w_max", "alpha_max"});
        if (l["v_max"]) seg.limits.v_max = given.v_max = r_.positive(l["v_max"], lp + ".v_max");
        if (l["a_max"]) seg.limits.a_max = given.a_max = r_.positive(l["a_max"], lp + ".a_max");
        if (l["w_max"]) seg.limits.w_max = given.w_max = r_.positive(l["w_max"], lp + ".w_max");
        if (l["alpha_max"]) seg.limits.alpha_max = given.alpha_max = r_.positive(l["alpha_max"], lp + ".alpha_max");
      }
      const DurationPolicy policy =
          g["duration_policy"] ? durationPolicy(g["duration_policy"], path + ".duration_policy") : default_policy;
      if (seg.duration > 0 && seg.law != TrajectorySegment::Law::Step) {
        // The segment's path: |offset| m and |angle| rad (|angle| < pi: the short way).
        const TimeLaw law = seg.law == TrajectorySegment::Law::Quintic ? TimeLaw::Quintic : TimeLaw::Trapezoid;
        const DurationBounds b = durationBounds(seg.offset.norm(), std::abs(seg.angle), law, seg.accel_fraction, given);
        if (policy == DurationPolicy::Stretch) {
          seg.duration = std::max(seg.duration, b.shortest());
        } else if (const std::string v = durationViolations(b, given, seg.duration); !v.empty()) {
          r_.fail(g["duration"], path + ".duration",
                  fmt::format("{} s is too short for the segment's limits: {} (give a longer duration, raise the "
                              "limit, or set duration_policy: stretch)",
                              seg.duration, v));
        }
      }
      if (g["pause"]) seg.pause = r_.nonNegative(g["pause"], path + ".pause");
      s.trajectory.push_back(seg);
    }
  }

  DurationPolicy durationPolicy(const YAML::Node& n, const std::string& path) const {
    return r_.choice<DurationPolicy>(n, path, {{"refuse", DurationPolicy::Refuse}, {"stretch", DurationPolicy::Stretch}});
  }

  /// obstacles: [{name, kind: fixed | human, center, size (half sizes), region, axis,
  /// stiffness, mass, damping_ratio, transient_limit}] (docs/collision.md).
  void readObstacles(const YAML::Node& n, Scenario& s) const {
    r_.requireSequence(n, "obstacles");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = fmt::format("obstacles[{}]", i);
      const YAML::Node o = n[i];
      r_.requireMap(o, path);
      r_.allowOnly(o, path, {"name", "kind", "center", "size", "radius", "half_height", "region", "axis", "stiffness",
                             "mass", "damping_ratio", "stance_hz", "transient_limit"});
      Obstacle b;
      b.name = o["name"] ? r_.text(o["name"], path + ".name") : fmt::format("obstacle{}", i);
      for (const Obstacle& prev : s.obstacles)
        if (prev.name == b.name) r_.fail(o["name"], path + ".name", "'" + b.name + "' is used twice");
      if (o["kind"])
        b.kind = r_.choice<Obstacle::Kind>(o["kind"], path + ".kind", {{"fixed", Obstacle::Kind::Fixed}, {"human", Obstacle::Kind::Human}});
      b.center = r_.position(r_.require(o, "center", path), path + ".center");
      const bool human = b.kind == Obstacle::Kind::Human;
      for (const char* key : {"region", "axis", "stiffness", "mass", "damping_ratio", "stance_hz", "radius", "half_height"})
        if (o[key] && !human) r_.fail(o[key], path + "." + key, "only a human obstacle (kind: human) has it");
      if (const YAML::Node z = o["size"]) {
        if (human) r_.fail(z, path + ".size", "a human obstacle is a cylinder: give radius and half_height");
        b.half_size = r_.position(z, path + ".size");
        if (!(b.half_size.array() > 0).all()) r_.fail(z, path + ".size", "half sizes must be positive (m)");
      }
      if (o["radius"]) b.radius = r_.inRange(o["radius"], path + ".radius", 0, 2, "(]");
      if (o["half_height"]) b.half_height = r_.inRange(o["half_height"], path + ".half_height", 0, 2, "(]");
      if (o["stance_hz"]) b.stance_hz = r_.inRange(o["stance_hz"], path + ".stance_hz", 0, 100);
      if (o["region"]) b.region = r_.region(o["region"], path + ".region");
      const BodyRegionLimits& L = isoTs15066Regions()[static_cast<std::size_t>(b.region)];
      if (const YAML::Node a = o["axis"]) {
        const Vec3 v = r_.vec3(a, path + ".axis");
        if (!(v.norm() > 1e-9)) r_.fail(a, path + ".axis", "must not be zero");
        if (std::abs(v.z()) > 1e-9 * v.norm()) r_.fail(a, path + ".axis", "must be horizontal (z = 0)");
        b.axis = v.normalized();
      }
      b.stiffness = o["stiffness"] ? r_.positive(o["stiffness"], path + ".stiffness") : L.k;
      b.mass = o["mass"] ? r_.positive(o["mass"], path + ".mass") : L.m_H;
      if (o["damping_ratio"]) b.damping_ratio = r_.inRange(o["damping_ratio"], path + ".damping_ratio", 0, 10);
      b.transient_limit = o["transient_limit"] ? r_.positive(o["transient_limit"], path + ".transient_limit")
                                               : (human ? 2.0 * L.F_max : 0.0);
      s.obstacles.push_back(b);
    }
  }

  void readDisturbances(const YAML::Node& n, const Model& m, Scenario& s) const {
    r_.requireSequence(n, "disturbances");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = fmt::format("disturbances[{}]", i);
      const YAML::Node d = n[i];
      r_.allowOnly(d, path, {"shape", "link", "frame", "point", "force", "moment", "start", "end", "width", "ramp",
                             "times", "forces", "moments", "expected"});
      WrenchProfile w;
      if (d["expected"]) w.expected = flag(d["expected"], path + ".expected");
      w.shape = r_.choice<WrenchProfile::Shape>(r_.require(d, "shape", path), path + ".shape",
                                                {{"constant", WrenchProfile::Shape::Constant},
                                                 {"impulse", WrenchProfile::Shape::Impulse},
                                                 {"trapezoid", WrenchProfile::Shape::Trapezoid},
                                                 {"sampled", WrenchProfile::Shape::Sampled}});
      if (d["link"] && d["frame"]) r_.fail(d, path, "give either link or frame, not both");
      Vec3 offset = Vec3::Zero();
      Mat3 R = Mat3::Identity();
      if (d["frame"]) {
        const Frame& f = m.frames[frameOf(m, d["frame"], path + ".frame")];
        w.body = f.body;
        offset = f.placement.p;
        R = f.placement.R;
      } else {
        const std::string link = r_.text(r_.require(d, "link", path), path + ".link");
        w.body = m.bodyId(link);
        if (w.body < 0) r_.fail(d["link"], path + ".link", "unknown link '" + link + "'");
      }
      w.link = m.body_names[w.body];
      w.point = offset + R * (d["point"] ? r_.vec3(d["point"], path + ".point") : Vec3::Zero());
      if (d["force"]) w.wrench.head<3>() = r_.vec3(d["force"], path + ".force");
      if (d["moment"]) w.wrench.tail<3>() = r_.vec3(d["moment"], path + ".moment");
      if (d["start"]) w.start = r_.nonNegative(d["start"], path + ".start");
      switch (w.shape) {
        case WrenchProfile::Shape::Constant:
          w.end = d["end"] ? r_.number(d["end"], path + ".end") : 1e300;
          break;
        case WrenchProfile::Shape::Impulse:
          w.end = w.start + r_.positive(r_.require(d, "width", path), path + ".width");
          break;
        case WrenchProfile::Shape::Trapezoid:
          w.end = r_.number(r_.require(d, "end", path), path + ".end");
          w.ramp = d["ramp"] ? r_.nonNegative(d["ramp"], path + ".ramp") : 0.0;
          if (2 * w.ramp > w.end - w.start) r_.fail(d["ramp"], path + ".ramp", "two ramps must fit between start and end");
          break;
        case WrenchProfile::Shape::Sampled: {
          const YAML::Node t = r_.require(d, "times", path), f = r_.require(d, "forces", path);
          r_.requireSequence(t, path + ".times");
          r_.requireSequence(f, path + ".forces");
          if (t.size() < 2 || f.size() != t.size()) r_.fail(f, path + ".forces", "needs one force per time (at least 2)");
          const YAML::Node mo = d["moments"];
          if (mo && (!mo.IsSequence() || mo.size() != t.size())) r_.fail(mo, path + ".moments", "needs one moment per time");
          for (std::size_t k = 0; k < t.size(); ++k) {
            const double tk = r_.number(t[k], fmt::format("{}.times[{}]", path, k));
            if (!w.times.empty() && !(tk > w.times.back()))
              r_.fail(t[k], fmt::format("{}.times[{}]", path, k), "times must increase strictly");
            w.times.push_back(tk);
            Vec6 v = Vec6::Zero();
            v.head<3>() = r_.vec3(f[k], fmt::format("{}.forces[{}]", path, k));
            if (mo) v.tail<3>() = r_.vec3(mo[k], fmt::format("{}.moments[{}]", path, k));
            w.samples.push_back(v);
          }
          w.start = w.times.front();
          w.end = w.times.back();
          break;
        }
      }
      if (!(w.end > w.start)) r_.fail(d, path, "must end after it starts");
      s.disturbances.push_back(w);
    }
  }

  void readSensors(const YAML::Node& n, Scenario& s) const {
    r_.allowOnly(n, "sensors", {"noise", "quantisation", "delay", "seed", "velocity", "stale_timeout"});
    if (n["stale_timeout"]) {
      s.sensors.stale_timeout = r_.inRange(n["stale_timeout"], "sensors.stale_timeout", 0, 1e3, "(]");
      if (s.sensors.stale_timeout < s.plant.dt)
        r_.fail(n["stale_timeout"], "sensors.stale_timeout", "must be at least plant.dt");
    }
    if (n["velocity"])
      s.sensors.differentiate_qd = r_.choice<bool>(n["velocity"], "sensors.velocity",
                                                   {{"measured", false}, {"differentiated", true}});
    if (const YAML::Node z = n["noise"]) {
      r_.allowOnly(z, "sensors.noise", {"q", "qd"});
      if (z["q"]) s.sensors.noise_q = r_.nonNegative(z["q"], "sensors.noise.q");
      if (z["qd"]) s.sensors.noise_qd = r_.nonNegative(z["qd"], "sensors.noise.qd");
    }
    if (const YAML::Node z = n["quantisation"]) {
      r_.allowOnly(z, "sensors.quantisation", {"q", "qd"});
      if (z["q"]) s.sensors.quantum_q = r_.nonNegative(z["q"], "sensors.quantisation.q");
      if (z["qd"]) s.sensors.quantum_qd = r_.nonNegative(z["qd"], "sensors.quantisation.qd");
    }
    if (n["delay"]) {
      s.sensors.delay = r_.nonNegative(n["delay"], "sensors.delay");
      const double k = s.sensors.delay / s.plant.dt;
      if (std::abs(k - std::round(k)) > 1e-6) r_.fail(n["delay"], "sensors.delay", "must be a whole number of plant.dt");
      if (k > 1000) r_.fail(n["delay"], "sensors.delay", "must be at most 1000 plant steps");
    }
    if (n["seed"]) s.sensors.seed = static_cast<unsigned>(r_.nonNegative(n["seed"], "sensors.seed"));
  }

  /// A person walking straight at a point from a direction (docs/scenario-format.md):
  /// from `distance` away at `speed`, stopping `stop` short of it, staying, then
  /// walking back out the way they came.
  HumanPath readApproach(const YAML::Node& a, const std::string& p) const {
    r_.allowOnly(a, p, {"to", "direction", "distance", "stop", "speed", "start", "arrive", "stay"});
    if (a["start"] && a["arrive"]) r_.fail(a, p, "give start or arrive, not both");
    const YAML::Node to = r_.require(a, "to", p);
    if (!to.IsSequence() || to.size() != 2) r_.fail(to, p + ".to", "must be [x, y] in S");
    const Vec3 target(r_.length(to[0], p + ".to[0]"), r_.length(to[1], p + ".to[1]"), 0.0);
    const double dir = r_.angle(r_.require(a, "direction", p), p + ".direction");
    const double distance = a["distance"] ? r_.positive(a["distance"], p + ".distance") : 3.0;
    const double stop = a["stop"] ? r_.nonNegative(a["stop"], p + ".stop") : 0.75;
    if (!(stop < distance)) r_.fail(a["stop"], p + ".stop", "must be less than the distance");
    if (distance > YamlReader::kMaxLength) r_.fail(a["distance"], p + ".distance", "must be at most 1000 m");
    const double speed = r_.inRange(r_.require(a, "speed", p), p + ".speed", 0.0, 10.0, "(]");
    double start = a["start"] ? r_.nonNegative(a["start"], p + ".start") : 0.0;
    const double stay = a["stay"] ? r_.nonNegative(a["stay"], p + ".stay") : 5.0;
    if (a["arrive"]) start = r_.nonNegative(a["arrive"], p + ".arrive") - (distance - stop) / speed;  // may be < 0: already walking
    // The person comes from `direction` (the angle in S of where they start, seen from the point).
    const Vec3 u(std::cos(dir), std::sin(dir), 0.0);
    const Vec3 far = target + distance * u, near = target + stop * u;
    const double walk = (distance - stop) / speed;
    HumanPath hp;
    hp.times = {start, start + walk};
    hp.positions = {far, near};
    if (stay > 0) {
      hp.times.push_back(start + walk + stay);
      hp.positions.push_back(near);
    }
    hp.times.push_back(hp.times.back() + walk);
    hp.positions.push_back(far);
    if (start > 0) {  // standing at the far point until then
      hp.times.insert(hp.times.begin(), 0.0);
      hp.positions.insert(hp.positions.begin(), far);
    }
    return hp;
  }

  void readSafety(const YAML::Node& n, const Model& m, Scenario& s) const {
    s.safety.enabled = true;
    s.safety.setup = detail::readSafetySetup(r_, n, "safety", m, base_dir_, {"humans"});
    if (!n["max_rate_change"]) s.safety.setup.config.max_rate_change = 2.0;
    if (const YAML::Node h = n["humans"]) {
      r_.requireSequence(h, "safety.humans");
      for (std::size_t i = 0; i < h.size(); ++i) {
        const std::string p = fmt::format("safety.humans[{}]", i);
        r_.allowOnly(h[i], p, {"path", "approach"});
        if (h[i]["approach"]) {
          if (h[i]["path"]) r_.fail(h[i], p, "give a path or an approach, not both");
          s.safety.humans.push_back(readApproach(h[i]["approach"], p + ".approach"));
          continue;
        }
        const YAML::Node path = r_.require(h[i], "path", p);
        r_.requireSequence(path, p + ".path");
        HumanPath hp;
        for (std::size_t k = 0; k < path.size(); ++k) {
          const std::string pk = fmt::format("{}.path[{}]", p, k);
          if (!path[k].IsSequence() || path[k].size() != 3) r_.fail(path[k], pk, "must be [t, x, y]");
          const double t = r_.number(path[k][0], pk + "[0]");
          if (!hp.times.empty() && !(t > hp.times.back())) r_.fail(path[k], pk, "times must increase strictly");
          hp.times.push_back(t);
          hp.positions.emplace_back(r_.number(path[k][1], pk + "[1]"), r_.number(path[k][2], pk + "[2]"), 0.0);
        }
        if (hp.times.empty()) r_.fail(path, p + ".path", "needs at least one point");
        s.safety.humans.push_back(hp);
      }
    }
  }

  void readOutputs(const YAML::Node& n, Scenario& s) const {
    r_.allowOnly(n, "outputs", {"log_rate_hz", "plots", "animation", "animation_fps"});
    if (n["log_rate_hz"]) s.outputs.log_rate_hz = r_.positive(n["log_rate_hz"], "outputs.log_rate_hz");
    if (n["plots"]) s.outputs.plots = flag(n["plots"], "outputs.plots");
    if (n["animation"]) s.outputs.animation = flag(n["animation"], "outputs.animation");
    if (n["animation_fps"]) s.outputs.animation_fps = r_.positive(n["animation_fps"], "outputs.animation_fps");
  }

  void readMujoco(const YAML::Node& n, Scenario& s) const {
    r_.allowOnly(n, "mujoco", {"rollers_per_wheel", "roller_radius_fraction", "roller_mass_fraction", "friction",
                               "wheel_time_constant", "wheel_torque_max", "link_radius", "substeps", "base_pose",
                               "base_rate_hz", "settle_time", "frames", "frames_fps", "video", "image_size", "integrator"});
    if (n["integrator"])
      s.mujoco.model.integrator = r_.choice<RollerModelOptions::Integrator>(
          n["integrator"], "mujoco.integrator",
          {{"implicit", RollerModelOptions::Integrator::Implicit}, {"euler", RollerModelOptions::Integrator::Euler}});
    ScenarioMujoco& m = s.mujoco;
    if (n["rollers_per_wheel"])
      m.model.rollers_per_wheel = r_.wholeNumber(n["rollers_per_wheel"], "mujoco.rollers_per_wheel", 6, 64);
    if (n["roller_radius_fraction"])
      m.model.roller_radius_fraction =
          r_.inRange(n["roller_radius_fraction"], "mujoco.roller_radius_fraction", 0, 0.5, "()");
    if (n["roller_mass_fraction"])
      m.model.roller_mass_fraction = r_.inRange(n["roller_mass_fraction"], "mujoco.roller_mass_fraction", 0, 1, "()");
    if (n["friction"]) m.model.friction = r_.positive(n["friction"], "mujoco.friction");
    if (n["wheel_time_constant"]) m.model.wheel_time_constant = r_.positive(n["wheel_time_constant"], "mujoco.wheel_time_constant");
    if (n["wheel_torque_max"]) m.model.wheel_torque_max = r_.nonNegative(n["wheel_torque_max"], "mujoco.wheel_torque_max");
    if (n["link_radius"]) m.model.link_radius = r_.positive(n["link_radius"], "mujoco.link_radius");
    if (n["substeps"]) m.substeps = r_.wholeNumber(n["substeps"], "mujoco.substeps", 1, 100);
    if (n["base_pose"])
      m.base_pose = r_.choice<ScenarioMujoco::BasePose>(n["base_pose"], "mujoco.base_pose",
                                                        {{"ground_truth", ScenarioMujoco::BasePose::GroundTruth},
                                                         {"odometry", ScenarioMujoco::BasePose::Odometry}});
    if (n["base_rate_hz"]) {
      m.base_rate_hz = r_.positive(n["base_rate_hz"], "mujoco.base_rate_hz");
      r_.decimation(n["base_rate_hz"], "mujoco.base_rate_hz", m.base_rate_hz, 1.0 / s.controller_rate_hz,
                    "must divide controller.rate_hz into whole cycles");
    }
    if (n["settle_time"]) m.settle_time = r_.nonNegative(n["settle_time"], "mujoco.settle_time");
    if (n["frames"]) m.frames = flag(n["frames"], "mujoco.frames");
    if (n["frames_fps"]) m.frames_fps = r_.positive(n["frames_fps"], "mujoco.frames_fps");
    if (n["video"]) m.video = flag(n["video"], "mujoco.video");
    if (n["image_size"]) {
      const Eigen::VectorXd v = vector(n["image_size"], "mujoco.image_size", 2);
      if (v[0] < 64 || v[1] < 64 || v[0] > 4096 || v[1] > 4096 || v != v.array().round().matrix())
        r_.fail(n["image_size"], "mujoco.image_size", "must be [width, height], whole pixels in 64..4096");
      m.model.image_width = static_cast<int>(v[0]);
      m.model.image_height = static_cast<int>(v[1]);
    }
  }

  const YamlReader& r_;
  std::string base_dir_;
};

}  // namespace

std::unique_ptr<detail::ScenarioTreeReader> detail::makeScenarioTreeReader(const YamlReader& r, std::string base_dir) {
  return std::make_unique<ScenarioReader>(r, std::move(base_dir));
}

ModelPtr scenarioModel(const Scenario& scenario) {
  if (scenario.model) return scenario.model;
  Model m = scenario.robot_path.empty() ? loadDefaultRobot() : loadRobot(scenario.robot_path);
  if (scenario.decouple_base) decoupleBase(m);
  return shareModel(std::move(m));
}

std::vector<Scenario> loadScenariosYaml(const std::string& text, const std::string& source_name,
                                        const std::string& base_dir) {
  const YamlReader r(source_name);
  const YAML::Node root = r.parse(text);
  r.requireMap(root, "");
  std::string name = std::filesystem::path(source_name).stem().string();
  if (root["name"]) name = r.text(root["name"], "name");
  ScenarioReader reader(r, base_dir);
  std::vector<Scenario> out;
  const YAML::Node variants = root["variants"];
  if (const YAML::Node sweep = root["sweep"]) {  // a study: its nominal scenario here, its runs by SweepStudy
    if (variants) r.fail(variants, "variants", "a file with a sweep cannot list variants (give the sweep a values: list)");
    detail::readSweepSpec(r, sweep, base_dir);
  }
  if (!variants) {
    out.push_back(reader.read(root, name, ""));
    return out;
  }
  r.requireSequence(variants, "variants");
  if (variants.size() == 0) r.fail(variants, "variants", "must list at least one variant");
  YAML::Node base = YAML::Clone(root);
  base.remove("variants");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string path = fmt::format("variants[{}]", i);
    r.allowOnly(variants[i], path, {"name", "set"});
    const std::string vname = r.text(r.require(variants[i], "name", path), path + ".name");
    for (const Scenario& prev : out)
      if (prev.variant == vname) r.fail(variants[i]["name"], path + ".name", "'" + vname + "' is used twice");
    const YAML::Node set = r.require(variants[i], "set", path);
    r.requireMap(set, path + ".set");
    if (set["variants"]) r.fail(set, path + ".set", "a variant cannot have variants");
    out.push_back(reader.read(merged(base, set), name, vname));
  }
  return out;
}

std::vector<Scenario> loadScenarios(const std::string& path) {
  return loadScenariosYaml(detail::readTextFile(path, "scenario file"), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace omniwbc
