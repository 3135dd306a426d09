#include "omniwbc/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "omniwbc/core/text.hpp"

#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/sim/builtin_engine.hpp"

namespace omniwbc {
namespace {

/// The plant's settings; with a model error, the base loop keeps the gain it was
/// tuned with on the controller's model (diag M_vv nominal / true at the start).
PlantConfig plantOf(const Scenario& s, const Model& nominal, const Model& truth) {
  PlantConfig p = s.plant;
  if (s.controller.mode == Bodies::Arm && p.base_drive == BaseDrive::Velocity) p.base_drive = BaseDrive::Locked;
  if (&nominal != &truth && nominal.n_base > 0 && s.q0.size() == nominal.nv) {
    Data dn(nominal), dt(truth);
    if (crba(nominal, dn, s.q0) == Status::Ok && crba(truth, dt, s.q0) == Status::Ok)
      for (int i = 0; i < 3; ++i) p.base_gain_scale[i] = dn.M(i, i) / dt.M(i, i);
  }
  return p;
}

/// The robot the engine simulates: the controller's, or the scenario's true robot (ModelError).
ModelPtr plantModel(const ModelPtr& model, const Scenario& s) {
  return s.model_error.any() ? shareModel(trueModel(*model, s.model_error)) : model;
}

std::unique_ptr<Engine> makeEngine(const ModelPtr& nominal, const ModelPtr& model, const Scenario& s,
                                   const EngineFactory& factory) {
  if (!factory && !s.obstacles.empty())
    throw Error(s.source, cat("the scenario has ", s.obstacles.size(),
                              " obstacle(s): contacts with bodies need the MuJoCo engine (--engine mujoco); the "
                              "built-in engine has no contact geometry"));
  return factory ? factory(model, s) : std::make_unique<BuiltinEngine>(model, plantOf(s, *nominal, *model));
}

std::string stateText(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Eigen::IOFormat f(4, Eigen::DontAlignCols, " ", " ");
  std::ostringstream os;
  os << "q = [" << q.transpose().format(f) << "], qd = [" << qd.transpose().format(f) << "]";
  return os.str();
}

}  // namespace

const char* toString(SimResult::End end) noexcept {
  switch (end) {
    case SimResult::End::Completed: return "completed";
    case SimResult::End::Diverged: return "diverged";
    case SimResult::End::ControllerFault: return "controller_fault";
    case SimResult::End::StartRefused: return "start_refused";
    case SimResult::End::ModelFault: return "model_fault";
    case SimResult::End::Interrupted: return "interrupted";
  }
  return "unknown";
}

Simulator::Simulator(ModelPtr model, const Scenario& scenario, const EngineFactory& engine)
    : Simulator(modelOf(model, "Simulator"), model, scenario, engine) {}

namespace {
// The number of plant steps is bounded (docs/simulator.md "Long runs": the log
// streams and the in-memory log is thinned, so memory does not bound the
// duration; this keeps step counts and times exact in 64-bit arithmetic).
void checkRunSize(const Scenario& scenario) {
  constexpr double kMaxSteps = 1e10;
  const double dt = scenario.plant.dt, duration = scenario.duration;
  const double steps = duration / dt;
  if (!(steps <= kMaxSteps))
    throw Error(scenario.source, cat("duration / plant.dt = ", general(steps, 4), " steps, more than the limit of 1e10 (",
                                      "duration ", general(duration, 6), " s, plant.dt ", general(dt, 6),
                                      " s): shorten the run or raise plant.dt"));
}
}  // namespace

Simulator::Simulator(const Scenario& scenario, const EngineFactory& engine)
    : Simulator(modelOf(scenario.model, "Simulator (the scenario has no model)"), scenario.model, scenario, engine) {}

Simulator::Simulator(const Model& model, ModelPtr owner, const Scenario& scenario, const EngineFactory& engine)
    : owner_(std::move(owner)), model_(model), scenario_(scenario), controller_(owner_, scenario.controller),
      engine_(makeEngine(owner_, plantModel(owner_, scenario), scenario, engine)),
      wrenches_(scenario.disturbances.size()),
      sensor_(scenario.sensors, model.nv, scenario.plant.dt, model.n_base, scenario.faults), truth_(model), tau_ext_(Eigen::VectorXd::Zero(model.nv)),
      tau_one_(Eigen::VectorXd::Zero(model.nv)), tau_hold_(Eigen::VectorXd::Zero(model.nv)), J_(6, model.nv),
      reaction_(scenario.reaction) {
  if (scenario.q0.size() != model.nv || scenario.qd0.size() != model.nv)
    throw Error(scenario.source, "start state does not have nv entries");
  wheel_cmd_hold_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.wheels.size()));
  for (const WrenchProfile& w : scenario.disturbances)
    if (w.body < 0 || w.body >= model.nv) throw Error(scenario.source, "disturbance on unknown link '" + w.link + "'");
  const int frame = controller_.config().frame;
  if (const Status s = forwardKinematics(model_, truth_, scenario.q0); s != Status::Ok)
    throw Error(scenario.source, cat("start state: forward kinematics failed (", toString(s), ")"));
  const SE3& X0 = truth_.oMf[frame];
  trajectory_ = std::make_unique<ScenarioTrajectory>(scenario_, X0.p, Eigen::Quaterniond(X0.R));
  std::vector<std::string> poi_names;
  if (scenario.safety.enabled) {
    SafetyConfig cfg = scenario.safety.setup.config;
    cfg.reference_frame = frame;  // the SMU scales the controller's set point
    smu_ = std::make_unique<SafeMotionUnit>(owner_, scenario.safety.setup.pois, scenario.safety.setup.curves, cfg);
    smu_response_ = smu_->makeResponse();
    smu_request_.moving = scenario.controller.mode;
    smu_request_.humans.resize(3, static_cast<Eigen::Index>(scenario.safety.humans.size()));
    clock_ = TimeScaling(cfg.max_rate_change);
    for (const PointOfInterest& p : smu_->pois()) poi_names.push_back(p.name);
  }
  using Kind = CollisionReactionConfig::Kind;
  if (!smu_ && scenario.reaction.kind == Kind::Stop) clock_ = TimeScaling(scenario.reaction.stop_rate);
  use_clock_ = smu_ || scenario.reaction.kind != Kind::None;
  log_.layout(model.joint_names, static_cast<int>(model.wheels.size()), poi_names,
              scenario.controller.observer.detection || !scenario.obstacles.empty());
  checkRunSize(scenario_);
  // Faults the engine cannot carry are refused, not ignored (docs/reliability.md, "Faults in the loop").
  for (const FaultEvent& f : scenario_.faults) {
    if (f.kind == FaultEvent::Kind::TorqueBias && !engine_->appliedTorque())
      throw Error(scenario.source, cat("faults: torque_bias needs the engine's applied joint torques (the observer's "
                                       "input), which the ", engine_->name(), " engine does not give: use the built-in engine"));
    if (f.kind == FaultEvent::Kind::BaseCommandLoss && !engine && plantOf(scenario_, model_, model_).base_drive != BaseDrive::Velocity)
      throw Error(scenario.source, "faults: base_command_loss needs a velocity-driven base (plant.base_drive: velocity, "
                                   "not torque or locked, nor controller.mode: arm): the watchdog acts on the base's "
                                   "velocity command");
  }
  row_.assign(static_cast<std::size_t>(log_.width), 0.0);
}


void Simulator::updateTruth() {
  if (truth_current_) return;
  check(forwardKinematics(model_, truth_, engine_->q()), "forward kinematics of the true state");
  truth_current_ = true;
}

void Simulator::externalTorques(double t) {
  tau_ext_.setZero();
  wrench_task_.setZero();
  wrench_total_.setZero();
  const Frame& task = model_.frames[controller_.config().frame];
  n_wrenches_ = 0;
  for (const WrenchProfile& w : scenario_.disturbances) {
    const Vec6 F = w.at(t);
    if (F.isZero(0.0)) continue;
    // The residual decays within 5 time constants 1 / K_O after the push ends.
    if (w.expected) expected_until_ = t + std::max(0.1, 5.0 / scenario_.controller.observer.gain);
    updateTruth();
    const Vec3 p_task = truth_.oMi[task.body].act(task.placement.p);
    wrenches_[n_wrenches_++] = AppliedWrench{w.body, w.point, F};
    wrench_total_ += F;
    if (!check(wrenchTorques(model_, truth_, w.body, w.point, F, tau_one_), "disturbance torques")) tau_one_.setZero();
    tau_ext_ += tau_one_;
    if (w.body == task.body) {  // what a wrist force/torque sensor would read, moved to the task point
      const Vec3 p = truth_.oMi[w.body].act(w.point);
      wrench_task_.head<3>() += F.head<3>();
      wrench_task_.tail<3>() += F.tail<3>() + (p - p_task).cross(F.head<3>());
    }
  }
}

void Simulator::safetyStep(double t, const DesiredPose& nominal) {
  // Algorithm 1 on the nominal (unscaled) set-point twist: s is the largest
  // time rate at which every active POI stays under its curve.
  smu_request_.q = sensor_.q();
  smu_request_.base_rates = controller_.baseReferenceRate(nominal);
  // The conservative bound: what the sensors say the robot does, at the clock's present rate.
  smu_request_.measured_rates = sensor_.qd();
  smu_request_.time_rate = clock_.rate();
  smu_request_.twist << nominal.v, nominal.w;
  for (std::size_t h = 0; h < scenario_.safety.humans.size(); ++h)
    smu_request_.humans.col(static_cast<Eigen::Index>(h)) = scenario_.safety.humans[h].at(t);
  // Bad input gives scaling 0 (stop), counted in SimResult::safety_faults.
  if (smu_->evaluate(smu_request_, smu_response_) != Status::Ok) ++safety_faults_;
}

void Simulator::clampWithinThreshold() {
  // Within the threshold the limit is hard: the rate never exceeds s.
  bool near = false;
  for (const PoiReport& r : smu_response_.pois) near = near || (r.within_threshold && r.scaling < 1.0);
  if (near) clock_.clampRate(smu_response_.scaling);
}

void Simulator::recordSafety(double* row, double t) {
  (void)t;
  using C = SimLog::PoiColumn;
  using State = SimLog::PoiState;
  row[log_.safetyColumn(SimLog::SafetyColumn::Scaling)] = smu_response_.scaling;
  row[log_.safetyColumn(SimLog::SafetyColumn::TimeRate)] = clock_.rate();
  for (std::size_t i = 0; i < smu_response_.pois.size(); ++i) {
    const PoiReport& r = smu_response_.pois[i];
    const PointOfInterest& p = smu_->pois()[i];
    const int k = static_cast<int>(i);
    auto put = [&](C c, double v) { row[log_.poiColumn(k, c)] = v; };
    if (!check(pointJacobian(model_, truth_, p.body, p.point, J_), "POI Jacobian of the safety record")) J_.setZero();
    const Vec3 v_actual = J_.topRows<3>() * engine_->qd();
    put(C::Mass, r.reflected_mass);
    put(C::VSafe, std::isfinite(r.v_safe) ? r.v_safe : 0.0);
    put(C::VDesired, r.v_u);                  // along u at the nominal time law
    put(C::VCommand, r.v_u * clock_.rate());  // what the relaxed time law asks for
    // Achieved, from the true state: along u, or for an along_motion POI its whole speed.
    put(C::VActual, p.along_motion ? v_actual.norm() : std::abs(v_actual.dot(r.direction)));
    put(C::Distance, std::isfinite(r.distance) ? r.distance : 1e9);
    put(C::State, SimLog::poiStateCode(r.within_threshold ? State::WithinThreshold
                                       : r.active         ? State::Active
                                                          : State::Inactive));
  }
}

void Simulator::reactToCollision(double t, SimResult& res, const DesiredPose& desired) {
  using Kind = CollisionReactionConfig::Kind;
  const ControllerOutput& o = controller_.output();
  res.reaction = scenario_.reaction.kind;
  if (res.reaction == Kind::None) return;
  res.reaction_time = t;
  if (res.reaction == Kind::Stop) {
    reaction_stop_ = true;          // the clock goes to rest at stop_rate
    controller_.setBaseBrake(true);  // and the base at its acceleration limit
    // A contact on the chassis: back off away from it, -r of the base
    // detector's residual (backwards from a blocked front, forwards from a push behind).
    const Eigen::Vector2d back = baseBackOffDisplacement(scenario_.reaction, o);
    if (!back.isZero(0.0)) controller_.backOffBase(back, scenario_.reaction.base_back_off_speed);
    return;
  }
  // Reflex and retract start from the measured pose (the controller's kinematics of this cycle).
  const Vec6 f = o.external_wrench_valid ? o.external_wrench : Vec6::Zero();
  reaction_.trigger(controller_.data().oMf[controller_.config().frame], desired.v, f);
  if (reaction_.stiffnessScale() < 1.0) (void)controller_.setStiffness(scenario_.controller.impedance.K * reaction_.stiffnessScale());
}

void Simulator::watchContacts(double t, SimResult& res) {
  const ContactReading c = engine_->contact();
  const double dt = scenario_.plant.dt;
  if (c.force > 0) {
    if (res.contact_time < 0) {
      res.contact_time = t;
      res.contact_obstacle = c.obstacle;
      res.contact_body = c.body;
    }
    if (c.force > res.peak_contact_force) {
      res.peak_contact_force = c.force;
      res.peak_contact_time = t;
    }
    if (c.power > 0) res.contact_energy += c.power * dt;  // the energy pushed into the obstacles
  }
  if (res.contact_time < 0) return;
  // At rest: every coordinate slower than 0.01 (m/s, rad/s), until the end.
  const bool still = engine_->qd().cwiseAbs().maxCoeff() < 0.01;
  if (!still) rest_since_ = -1;
  else if (rest_since_ < 0) rest_since_ = t;
}

void Simulator::recordCollision(double* row) {
  const ControllerOutput& o = controller_.output();
  const SimLog::Block& b = log_.collision;
  for (int i = 0; i < 6; ++i) row[b.at + i] = o.external_wrench_valid ? o.external_wrench[i] : 0.0;
  row[b.at + 6] = o.collision_ratio;
  row[b.at + 7] = o.collision ? 1.0 : 0.0;
  row[b.at + 8] = reaction_stop_ || reaction_.active() ? 1.0 : 0.0;
  row[b.at + 9] = engine_->contact().force;
}

void Simulator::recordRow(double t, const DesiredPose& desired) {
  const ControllerOutput& out = controller_.output();
  const int frame = controller_.config().frame;
  double* row = row_.data();
  auto put = [&](const SimLog::Block& b, const auto& v) {
    for (int i = 0; i < b.size; ++i) row[b.at + i] = v[i];
  };
  updateTruth();
  row[log_.t.at] = t;
  put(log_.q, engine_->q());
  put(log_.qd, engine_->qd());
  put(log_.tau, tau_hold_);  // the command held from this instant (arm rows are what the plant applies)
  put(log_.base_cmd, out.base_velocity);
  put(log_.base_twist_cmd, out.base_twist);
  if (log_.wheel_cmd.size > 0) put(log_.wheel_cmd, out.wheel_speeds);
  // The task frame's true pose and the error from the true state.
  const SE3& X = truth_.oMf[frame];
  const Eigen::Quaterniond qx(X.R);
  put(log_.pose_p, X.p);
  const double qv[4] = {qx.w(), qx.x(), qx.y(), qx.z()};
  put(log_.pose_q, qv);
  put(log_.desired_p, desired.p);
  const double dv[4] = {desired.q.w(), desired.q.x(), desired.q.y(), desired.q.z()};
  put(log_.desired_q, dv);
  if (!check(frameJacobian(model_, truth_, frame, J_), "task Jacobian of the log")) J_.setZero();
  const Vec6 twist = J_ * engine_->qd();
  PoseError e;
  if (!check(poseError(X, twist, desired, e), "pose error of the log")) {
    e.x.setZero();
    e.xd.setZero();
  }
  put(log_.error, e.x);
  put(log_.error_rate, e.xd);
  put(log_.wrench, wrench_total_);  // summed by externalTorques for this instant
  row[log_.limits.at] = static_cast<double>(out.limits);
  row[log_.safe.at] = out.safe_output ? 1.0 : 0.0;
  if (smu_) recordSafety(row, t);
  if (log_.collision.size > 0) recordCollision(row);
  metrics_.add(row);
  log_.append(row);
  if (on_record) on_record(row);
}

SimResult Simulator::run(const std::function<void(double)>& progress, bool record) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  SimResult res;
  const double dt = scenario_.plant.dt;
  const long steps = std::lround(scenario_.duration / dt);
  const long ctl_every = std::max(1L, std::lround(1.0 / (scenario_.controller_rate_hz * dt)));
  const long progress_every = std::max(1L, steps / 100);
  const bool shaping = scenario_.controller.shaping.enabled;
  // The in-memory log within its budget; the metrics online over every row.
  // Budget 0 ("no bound") still stops at 2^30 rows: SimLog indexes rows with int.
  constexpr long kMostRows = 1L << 30;
  log_.max_rows = log_budget_ > 0 ? std::clamp(static_cast<long>(log_budget_ / (sizeof(double) * row_.size())), 2L, kMostRows)
                                  : kMostRows;
  log_.startRows(record ? steps + 1 : 0);
  metrics_.begin(model_, scenario_, *trajectory_, log_, static_cast<double>(steps) * dt);
  fault_ = Status::Ok;
  safety_faults_ = 0;
  protective_stop_ = stale_hold_ = false;
  base_cmd_time_ = 0;
  if (const Status s0 = engine_->reset(scenario_.q0, scenario_.qd0); s0 != Status::Ok) {
    res.end = SimResult::End::StartRefused;
    res.message = cat("the ", engine_->name(), " engine refused the start state (", toString(s0), "): ", engine_->faultMessage());
    return res;
  }
  sensor_.reset(scenario_.q0, scenario_.qd0);
  controller_.reset(scenario_.q0, scenario_.qd0);
  clock_.reset(0.0, 1.0);
  reaction_stop_ = false;
  reaction_.reset();
  controller_.setBaseBrake(false);
  rest_since_ = -1;
  // A reflex of an earlier run lowered the stiffness: back to the scenario's.
  if (controller_.config().impedance.K != scenario_.controller.impedance.K)
    (void)controller_.setStiffness(scenario_.controller.impedance.K);
  expected_until_ = -1;
  controller_.clearCollision();
  if (smu_) smu_->reset();
  tau_hold_.setZero();
  base_cmd_hold_.setZero();
  wheel_cmd_hold_.setZero();
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    truth_current_ = false;  // the true kinematics, computed when first needed (updateTruth())
    externalTorques(t);
    sensor_.measure(engine_->sensedQ(), engine_->sensedQd(), t);  // with the scenario's sensor faults
    DesiredPose desired;
    if (use_clock_) {
      // The set point runs on the relaxed clock: same path, bounded deceleration.
      // A reflex or retract owns the set point; the unit scales its motion (the smaller speed wins).
      if (smu_ && k % ctl_every == 0) {
        safetyStep(t, reaction_.active() ? reaction_.nominal() : trajectory_->at(clock_.tau()));
        clampWithinThreshold();
      }
      if (reaction_.active()) {
        const ControllerOutput& o = controller_.output();
        desired = k % ctl_every == 0 ? reaction_.step(static_cast<double>(ctl_every) * dt, clock_.rate(),
                                                      o.external_wrench, o.external_wrench_valid)
                                     : reaction_.desired();
      } else {
        desired = trajectory_->atScaled(clock_.tau(), clock_.rate(), clock_.rateDot());
      }
    } else {
      desired = trajectory_->at(t);
    }
    if (k % ctl_every == 0) {
      if (smu_ && smu_response_.protective_stop) {
        // The Safe Motion Unit's protective stop: base command 0, the arm damped
        // to rest against gravity, the path clock held (restarted from the state after).
        // With stale measurements, no damping against a velocity the arm may no longer have.
        if (sensor_.stale()) controller_.holdSafe("safety: protective stop");
        else controller_.holdSafe("safety: protective stop", sensor_.q(), sensor_.qd());
        clock_.clampRate(0.0);
        protective_stop_ = true;
        ++res.safety_stop_cycles;
      } else if (sensor_.baseStale()) {
        // Stale measurements (docs/reliability.md, "Faults in the loop"): the safe
        // output until they are fresh; with a fresh arm (a frozen odometry) the arm is damped to rest.
        if (sensor_.stale()) controller_.holdSafe("sensors: stale joint state");
        else controller_.holdSafe("sensors: stale odometry", sensor_.q(), sensor_.qd());
        stale_hold_ = true;
        ++res.stale_sensor_cycles;
      } else {
        // After a hold: restarted from the fresh state, the torque rate limited from the hold's torque.
        if (protective_stop_ || stale_hold_) controller_.resume(sensor_.q(), sensor_.qd());
        protective_stop_ = stale_hold_ = false;
        // A declared push (disturbances[].expected) is no collision, nor the observer's lag after it.
        controller_.setExpectedInteraction(t <= expected_until_);
        // The observer's torques: what the engine applied (its torque limits
        // included), as the Panda's joint torque sensors measure them.
        if (const Eigen::VectorXd* applied = engine_->appliedTorque(); applied && k > 0)
          controller_.setMeasuredTorque(sensor_.torque(*applied, t));  // with a torque_bias fault
        const Status s = controller_.update(sensor_.q(), sensor_.qd(), desired, shaping ? &wrench_task_ : nullptr);
        const ControllerOutput& o = controller_.output();
        if (t > expected_until_) res.max_residual_ratio = std::max(res.max_residual_ratio, o.collision_ratio);
        if (o.collision && res.collision_time < 0) {
          res.collision_time = t;
          res.collision_joint = o.collision_joint;
          res.collision_wrench = o.external_wrench_valid ? o.external_wrench : Vec6::Zero();
          reactToCollision(t, res, desired);
        }
        res.limits |= o.limits;
        if (o.safe_output) ++res.safe_output_cycles;
        if (s != Status::Ok && res.safe_output_cycles == 1)
          res.message = cat("controller safe output at t = ", fixed(t, 3), " s: ", toString(s));
      }
      const ControllerOutput& out = controller_.output();
      tau_hold_ = out.tau;
      if (!faultActive(scenario_.faults, FaultEvent::Kind::BaseCommandLoss, t)) {  // a lost stream: the engine keeps the last
        base_cmd_hold_ = out.base_velocity;
        wheel_cmd_hold_ = out.wheel_speeds;
        base_cmd_time_ = t;
      }
    }
    if (record) {
      recordRow(t, desired);
      if (on_row) on_row(t);
    }
    res.end_time = t;
    if (fault_ != Status::Ok) {
      res.end = SimResult::End::ModelFault;
      res.message = cat("model fault at t = ", fixed(t, 3), " s: ", fault_stage_, " (", toString(fault_), ")");
      break;
    }
    if (k == steps) break;
    if (stop_ && stop_->load(std::memory_order_relaxed)) {
      res.end = SimResult::End::Interrupted;
      res.message = cat("interrupted at t = ", fixed(t, 3), " s of ", fixed(scenario_.duration, 3), " s");
      break;
    }
    if (use_clock_) {
      // The stop reaction brings the set point to rest at the clock's bounded deceleration.
      clock_.step(dt, reaction_stop_ ? 0.0 : smu_ ? smu_response_.scaling : 1.0);
      if (smu_) clampWithinThreshold();
    }
    const EngineInput in{tau_hold_, base_cmd_hold_, wheel_cmd_hold_, tau_ext_,
                         wrenches_.data(), n_wrenches_, t - base_cmd_time_};
    const Status ps = engine_->step(in);
    if (ps != Status::Ok) {
      res.end = SimResult::End::Diverged;
      const std::string why = engine_->faultMessage();
      res.message = cat("diverged at t = ", fixed(t + dt, 3), " s (", toString(ps), why.empty() ? "" : ", ", why,
                        "): ", stateText(engine_->q(), engine_->qd()));
      break;
    }
    watchContacts(t + dt, res);
    if (progress && k % progress_every == 0) progress(static_cast<double>(k) / static_cast<double>(steps));
  }
  if (record && log_.rows() > 0) log_.appendLast(row_.data());
  if (res.end == SimResult::End::Completed && res.safe_output_cycles > 0) res.end = SimResult::End::ControllerFault;
  if (res.contact_time >= 0) res.rest_time = rest_since_;
  res.velocity_clips = engine_->velocityClips();
  res.safety_faults = safety_faults_;
  // The fraction reached (a run that ended early does not show 100 %).
  if (progress) progress(steps > 0 ? res.end_time / (static_cast<double>(steps) * dt) : 1.0);
  res.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return res;
}

}  // namespace omniwbc
