#include "controller_adapter.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"

namespace omniwbc::ros_adapter {

const char* modeName(Bodies b) noexcept { return b == Bodies::Base ? "base" : b == Bodies::Arm ? "arm" : "whole"; }

namespace {

ControllerConfig configOf(const Scenario& sc, const ControllerParams& p) {
  ControllerConfig cfg = sc.controller;
  if (p.translational_stiffness >= 0) cfg.impedance.K.topLeftCorner<3, 3>() = p.translational_stiffness * Mat3::Identity();
  if (p.rotational_stiffness >= 0) cfg.impedance.K.bottomRightCorner<3, 3>() = p.rotational_stiffness * Mat3::Identity();
  if (!(p.rate > 0)) throw Error("omniwbc_controller", cat("~rate must be positive, not ", p.rate));
  cfg.dt = 1.0 / p.rate;
  return cfg;
}

void check(bool ok, const char* what) {
  if (!ok) throw Error("omniwbc_controller", what);
}

}  // namespace

ControllerAdapter::ControllerAdapter(const Scenario& sc, const ControllerParams& params)
    : model_(sc.model), base_cfg_(configOf(sc, params)), params_(params),
      ctl_(sc.model, base_cfg_, params.blend_time > 0 ? params.blend_time : -1.0), robot_(*sc.model, "omniwbc_controller"),
      fk_(*sc.model), gravity_(*sc.model),
      // The stop reaction brings the path clock to rest at its stop_rate (1/s^2), as the Simulator does.
      clock_(sc.reaction.kind == CollisionReactionConfig::Kind::Stop ? sc.reaction.stop_rate : 2.0),
      reaction_(sc.reaction) {
  const PathLimits& l = params.limits;
  check(params.state_timeout > 0, "~state_timeout must be positive");
  check(params.scaling_timeout >= 0 && params.wrench_timeout > 0, "~speed_scaling_timeout >= 0, ~wrench_timeout > 0");
  check(params.state_every >= 1, "~state_every must be at least 1");
  check(l.v_max > 0 && l.a_max > 0 && l.w_max > 0 && l.alpha_max > 0, "~path_*_max must be positive");
  base_cfg_ = ctl_.active().config();  // completed: K, xi and posture gains as the scenario gives them
  const Model& m = *model_;
  effort_.data.assign(static_cast<std::size_t>(m.armDofs()), 0.0);
  wheels_.data.assign(m.wheels.size(), 0.0);
  state_.tau.assign(static_cast<std::size_t>(m.armDofs()), 0.0);
  state_.status.reserve(64);  // the cycle then fills them without allocating
  state_.fault.reserve(64);
  state_.mode.reserve(16);
  state_.collision_joint.reserve(64);
  state_.reaction.reserve(16);
  state_.header.frame_id = params.world_frame;
}

std::string ControllerAdapter::equilibrium(const geometry_msgs::PoseStamped& p) {
  omniwbc_msgs::TrajectoryGoal g;
  g.header = p.header;
  g.pose = p.pose;
  return trajectory(g);
}

const char* const ControllerAdapter::kCollisionLatched =
    "a collision is latched and its reaction runs: call ~clear_collision first";

namespace {

/// Why a pose cannot be a goal; empty if it can.
std::string badPose(const geometry_msgs::Pose& pose) {
  const geometry_msgs::Quaternion& o = pose.orientation;
  const double n = std::sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z);
  if (!toVec3(pose.position).allFinite() || !std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
    return cat("a non-finite position or an orientation that is not a unit quaternion (norm ", n, ")");
  return {};
}

}  // namespace

bool sameFrame(const std::string& pose_frame, const std::string& path_frame, const std::string& world) {
  auto S = [&world](const std::string& f) { return f.empty() ? world : f; };  // empty: S
  return pose_frame.empty() || S(pose_frame) == S(path_frame);
}

std::string ControllerAdapter::trajectory(const omniwbc_msgs::TrajectoryGoal& g) {
  if (std::string why = badPose(g.pose); !why.empty()) return why;
  if (!(std::isfinite(g.duration) && g.duration >= 0)) return cat("duration ", g.duration, " is not >= 0");
  if (!g.law.empty() && g.law != "trapezoid" && g.law != "quintic")
    return "law '" + g.law + "' is not one of: trapezoid, quintic";
  if (!started_) return "no robot state yet";
  if (collision_seen_) return kCollisionLatched;
  PoseTrajectorySpec spec;
  spec.p1 = toVec3(g.pose.position);
  spec.q1 = toQuaternion(g.pose.orientation);
  spec.duration = g.duration;
  spec.law = g.law == "quintic" ? TimeLaw::Quintic : TimeLaw::Trapezoid;
  spec.limits = params_.limits;
  spec.duration_policy = params_.duration_policy;
  return startLegs({spec});
}

std::string ControllerAdapter::path(const nav_msgs::Path& p) {
  if (p.poses.empty()) return "no poses";
  if (p.poses.size() > kMaxPathPoses) return cat(p.poses.size(), " poses: at most ", kMaxPathPoses);
  // Untimed when every pose has the first one's stamp, and that is zero or the
  // header's: planners (navfn, global_planner) stamp every pose and the header
  // with the plan's time, which is a path without timing.
  const ros::Time& first = p.poses[0].header.stamp;
  bool timed = !first.isZero() && first != p.header.stamp;
  for (const geometry_msgs::PoseStamped& ps : p.poses) timed = timed || ps.header.stamp != first;
  if (timed && p.header.stamp.isZero())
    return "timed poses need the path's header stamp, the time their stamps count from";
  std::vector<PoseTrajectorySpec> specs(p.poses.size());
  ros::Time previous = p.header.stamp;
  for (std::size_t i = 0; i < p.poses.size(); ++i) {
    const geometry_msgs::PoseStamped& ps = p.poses[i];
    if (std::string why = badPose(ps.pose); !why.empty()) return cat("pose ", i, ": ", why);
    if (!sameFrame(ps.header.frame_id, p.header.frame_id, params_.world_frame))
      return cat("pose ", i, ": frame '", ps.header.frame_id, "' is not the path's '", p.header.frame_id, "'");
    PoseTrajectorySpec& spec = specs[i];
    spec.p1 = toVec3(ps.pose.position);
    spec.q1 = toQuaternion(ps.pose.orientation);
    spec.limits = params_.limits;
    if (timed) {
      if (ps.header.stamp <= previous)
        return cat("pose ", i, ": stamp ", ps.header.stamp.toSec(), " s is not after ", i == 0 ? "the path's " : "the last ",
                   previous.toSec(), " s");
      spec.duration = (ps.header.stamp - previous).toSec();
      spec.duration_policy = params_.duration_policy;
      previous = ps.header.stamp;
    }
  }
  if (!started_) return "no robot state yet";
  if (collision_seen_) return kCollisionLatched;
  return startLegs(std::move(specs));
}

std::string ControllerAdapter::startLegs(std::vector<PoseTrajectorySpec> specs) {
  // From where the set point is now, each leg from the end of the last.
  std::vector<PoseTrajectory> legs;
  legs.reserve(specs.size());
  Vec3 p = desired_.p;
  Eigen::Quaterniond q = desired_.q;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    specs[i].p0 = p;
    specs[i].q0 = q;
    try {
      legs.emplace_back(specs[i]);
    } catch (const Error& e) {
      return specs.size() == 1 ? std::string(e.what()) : cat("pose ", i, ": ", e.what());
    }
    p = specs[i].p1;
    q = specs[i].q1;
  }
  legs_ = std::move(legs);
  leg_ = 0;
  clock_.reset(0.0, std::min({1.0, scaling_, limit_}));  // a person near: the new path starts slowed down too
  return {};
}

void ControllerAdapter::speedScaling(double s, ros::WallTime now) noexcept {
  scaling_ = std::isfinite(s) ? std::clamp(s, 0.0, 1.0) : 0.0;  // NaN: stop
  last_scaling_ = now;
  have_scaling_ = true;
}

void ControllerAdapter::speedLimit(double s) noexcept { limit_ = std::isfinite(s) ? std::clamp(s, 0.0, 1.0) : 0.0; }

std::string ControllerAdapter::externalWrench(const geometry_msgs::WrenchStamped& w, ros::WallTime now) {
  Vec6 f;
  f << w.wrench.force.x, w.wrench.force.y, w.wrench.force.z, w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z;
  if (!f.allFinite()) return "a non-finite entry";
  if (!w.header.frame_id.empty() && w.header.frame_id != params_.world_frame)
    return "frame '" + w.header.frame_id + "': give the wrench in '" + params_.world_frame + "' (S)";
  wrench_ = f;
  last_wrench_ = now;
  have_wrench_ = true;
  return {};
}

std::string ControllerAdapter::setStiffness(const Mat6& K) {
  if (collision_seen_) return kCollisionLatched;
  const Status s = ctl_.setStiffness(K);
  return s == Status::Ok ? std::string() : cat("refused: ", toString(s), " (K must be finite, symmetric, SPD)");
}

std::string ControllerAdapter::setGains(const LiveGains& g) {
  if (collision_seen_) return kCollisionLatched;
  // From the K in force (a ~set_stiffness stays where no value is given), each
  // block isotropic at the value given, or the scenario's block at 0.
  const Model& m = *model_;
  Mat6 K = ctl_.active().config().impedance.K;
  const Mat6& K0 = base_cfg_.impedance.K;
  K.topLeftCorner<3, 3>() =
      g.translational_stiffness > 0 ? Mat3(g.translational_stiffness * Mat3::Identity()) : Mat3(K0.topLeftCorner<3, 3>());
  K.bottomRightCorner<3, 3>() =
      g.rotational_stiffness > 0 ? Mat3(g.rotational_stiffness * Mat3::Identity()) : Mat3(K0.bottomRightCorner<3, 3>());
  const Vec6 xi = g.damping_ratio > 0 ? Vec6::Constant(g.damping_ratio) : base_cfg_.impedance.xi;
  Eigen::VectorXd kp = base_cfg_.posture.kp, kd = base_cfg_.posture.kd;
  if (g.nullspace_stiffness >= 0) {  // franka's nullspace_stiffness: the arm joints, damped critically
    kp.tail(m.armDofs()).setConstant(g.nullspace_stiffness);
    kd.tail(m.armDofs()).setConstant(2.0 * std::sqrt(g.nullspace_stiffness));
  }
  // Every check first: a refusal changes nothing.
  if (const Status s = checkStiffness(K); s != Status::Ok) return cat("stiffness refused: ", toString(s));
  if (!(xi.array() > 0).all()) return "damping ratio refused: must be > 0";
  if (const Status s = ctl_.setStiffness(K); s != Status::Ok) return cat("stiffness refused: ", toString(s));
  if (const Status s = ctl_.setDampingRatio(xi); s != Status::Ok) return cat("damping ratio refused: ", toString(s));
  if (const Status s = ctl_.setPostureGains(kp, kd); s != Status::Ok)
    return s == Status::Singular
               ? std::string("posture gains refused: whole mode needs damping on every joint (nullspace_stiffness > 0)")
               : cat("posture gains refused: ", toString(s));
  return {};
}

std::string ControllerAdapter::unavailable(Bodies mode) const {
  const std::string& why = ctl_.unavailableReason(mode);
  return cat("mode ", modeName(mode), " is not available", why.empty() ? std::string(" for this robot") : ": " + why);
}

std::string ControllerAdapter::setMode(Bodies mode) {
  if (mode == ctl_.mode()) return {};
  if (collision_seen_) return kCollisionLatched;  // the reaction's set point is the old task frame's
  if (!started_) {  // the start mode: no law ran yet, nothing to blend
    const Status s = ctl_.requestMode(mode, robot_.q(), robot_.qd());
    return s == Status::Ok ? std::string() : unavailable(mode);
  }
  const Status s = ctl_.requestMode(mode, robot_.q(), robot_.qd());
  if (s == Status::NotAvailable)
    return ctl_.blending() ? "a switch is still blending" : unavailable(mode);
  if (s != Status::Ok) return cat("refused: ", toString(s));
  leg_ = legs_.size();  // the new task frame holds where it is
  holdCurrentPose();
  return {};
}

void ControllerAdapter::holdCurrentPose() noexcept {
  desired_ = DesiredPose{};
  if (forwardKinematics(*model_, fk_, robot_.q()) != Status::Ok) return;
  const SE3& X = fk_.oMf[static_cast<std::size_t>(ctl_.frame())];
  desired_.p = X.p;
  desired_.q = Eigen::Quaterniond(X.R);
  nominal_twist_.setZero();
  nominal_base_rate_.setZero();
}

double ControllerAdapter::requiredScaling(ros::WallTime now) const noexcept {
  // With a scaling timeout the scaling is required: none yet, or none for the
  // timeout (the safety unit went quiet, or never started), stops the set point.
  if (params_.scaling_timeout > 0 && (!have_scaling_ || (now - last_scaling_).toSec() > params_.scaling_timeout))
    return 0.0;
  return scaling_;
}

void ControllerAdapter::advanceSetPoint(double dt, ros::WallTime now) noexcept {
  nominal_twist_.setZero();
  if (reaction_.active()) {
    // A reflex or retract owns the set point; the safety unit's scaling slows
    // its motion too, through the clock's rate (the smaller speed wins).
    clock_.step(dt, requiredScaling(now));  // a safety node gone quiet stops it, as it stops a path
    clock_.clampRate(limit_);
    const ControllerOutput& o = ctl_.output();
    desired_ = reaction_.step(dt, clock_.rate(), o.external_wrench, o.external_wrench_valid);
    nominal_twist_ << reaction_.nominal().v, reaction_.nominal().w;
    nominal_base_rate_ = ctl_.active().baseReferenceRate(reaction_.nominal());
    return;
  }
  if (!pathActive()) {
    nominal_base_rate_ = ctl_.active().baseReferenceRate(desired_);  // held: zero, or NaN without base_follows_task
    return;
  }
  clock_.step(dt, reaction_stop_ ? 0.0 : requiredScaling(now));  // the stop reaction: to rest on the path
  clock_.clampRate(limit_);  // within a threshold the limit is hard
  const PoseTrajectory& leg = legs_[leg_];
  desired_ = leg.at(clock_.apply(leg));
  const DesiredPose nominal = leg.at(leg.law(clock_.tau()));  // at rate 1: what the safety unit scales
  nominal_twist_ << nominal.v, nominal.w;
  nominal_base_rate_ = ctl_.active().baseReferenceRate(nominal);  // what the safety unit scales, with the twist
  if (clock_.tau() >= leg.duration()) {
    desired_.v.setZero();  // every leg ends at rest
    desired_.w.setZero();
    desired_.a.setZero();
    desired_.alpha.setZero();
    ++leg_;
    // The next leg at the clock rate in force, with this leg's overshoot, so
    // that the legs' times add up whatever their lengths against the period.
    if (pathActive()) clock_.reset(clock_.tau() - leg.duration(), clock_.rate());
  }
}

bool ControllerAdapter::cycle(ros::WallTime now) noexcept {
  if (!robot_.complete()) return false;  // before the robot's first state
  if (!started_) {
    ctl_.reset(robot_.q(), robot_.qd());
    holdCurrentPose();  // hold the pose the task frame has at the first state
    started_ = true;
  }
  ++cycles_;
  if (expected_ && params_.expected_interaction_timeout > 0 &&
      (now - expected_stamp_).toSec() > params_.expected_interaction_timeout) {
    expected_ = false;  // a stale declaration: detection resumes
    expected_timed_out_ = true;
    ctl_.setExpectedInteraction(false);
  }
  if ((now - robot_.lastJointStates()).toSec() > params_.state_timeout)
    ctl_.holdSafe("stale joint states");
  else if ((now - robot_.lastOdometry()).toSec() > params_.state_timeout)
    ctl_.holdSafe("stale odometry", robot_.q(), robot_.qd());  // the arm's state is fresh: damped
  else {
    if (params_.measured_torque && robot_.effortValid()) ctl_.setMeasuredTorque(robot_.effort());  // else the commanded
    advanceSetPoint(ctl_.active().config().dt, now);
    const bool wrench = have_wrench_ && (now - last_wrench_).toSec() <= params_.wrench_timeout;
    (void)ctl_.update(robot_.q(), robot_.qd(), desired_, wrench ? &wrench_ : nullptr);  // not Ok: the safe output
    if (ctl_.output().collision && !collision_seen_) react();
  }
  fillCommands();
  return true;
}

void ControllerAdapter::react() noexcept {
  using Kind = CollisionReactionConfig::Kind;
  collision_seen_ = true;
  const CollisionReactionConfig& c = reaction_.config();
  if (c.kind == Kind::None) return;
  if (c.kind == Kind::Stop) {
    reaction_stop_ = true;   // the path clock to rest at stop_rate
    ctl_.setBaseBrake(true);  // the base to rest at its acceleration limit
    // A contact on the chassis: back off away from it (the base detector's
    // -r: backwards from a blocked front, forwards from a push behind), as the Simulator does.
    const Eigen::Vector2d back = baseBackOffDisplacement(c, ctl_.output());
    if (!back.isZero(0.0)) ctl_.backOffBase(back, c.base_back_off_speed);
    return;
  }
  // Reflex and retract from the measured task pose and the estimate of this cycle.
  const ControllerOutput& o = ctl_.output();
  leg_ = legs_.size();  // the path is left
  reaction_.trigger(ctl_.active().data().oMf[static_cast<std::size_t>(ctl_.frame())], desired_.v,
                    o.external_wrench_valid ? o.external_wrench : Vec6::Zero());
  if (reaction_.stiffnessScale() < 1.0) {
    K_before_reaction_ = ctl_.active().config().impedance.K;
    stiffness_lowered_ = ctl_.setStiffness(K_before_reaction_ * reaction_.stiffnessScale()) == Status::Ok;
  }
}

void ControllerAdapter::expectedInteraction(bool expected, ros::WallTime now) noexcept {
  expected_ = expected;
  expected_stamp_ = now;
  expected_timed_out_ = false;
  ctl_.setExpectedInteraction(expected);
}

void ControllerAdapter::clearCollision() noexcept {
  ctl_.clearCollision();
  if (stiffness_lowered_) (void)ctl_.setStiffness(K_before_reaction_);  // whether the reaction still runs or not
  stiffness_lowered_ = false;
  reaction_.reset();
  reaction_stop_ = false;
  ctl_.setBaseBrake(false);
  collision_seen_ = false;
  leg_ = legs_.size();
  holdCurrentPose();  // from the measured pose: not back to a set point the back-off or the contact left
}

void ControllerAdapter::fillCommands() noexcept {
  const Model& m = *model_;
  const ControllerOutput& out = ctl_.output();
  for (int j = 0; j < m.armDofs(); ++j) effort_.data[static_cast<std::size_t>(j)] = out.tau[m.n_base + j];
  if (params_.subtract_gravity && gravityTorques(m, gravity_, robot_.q()) == Status::Ok && gravity_.gravity.allFinite())
    for (int j = 0; j < m.armDofs(); ++j) effort_.data[static_cast<std::size_t>(j)] -= gravity_.gravity[m.n_base + j];
  cmd_vel_.linear.x = out.base_twist[0];
  cmd_vel_.linear.y = out.base_twist[1];
  cmd_vel_.angular.z = out.base_twist[2];
  for (std::size_t w = 0; w < wheels_.data.size(); ++w) wheels_.data[w] = out.wheel_speeds[static_cast<Eigen::Index>(w)];
}

void ControllerAdapter::fillState(ros::Time stamp) noexcept {
  const Model& m = *model_;
  const ControllerOutput& out = ctl_.output();
  state_.header.stamp = stamp;
  state_.mode = modeName(ctl_.mode());
  state_.blending = ctl_.blending();
  state_.tool_pose = toPose(ctl_.active().data().oMf[static_cast<std::size_t>(ctl_.frame())]);
  state_.desired_pose = toPose(desired_.p, desired_.q);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    state_.desired_twist[i] = nominal_twist_[k];
    state_.pose_error[i] = out.error.x[k];
    state_.pose_error_rate[i] = out.error.xd[k];
  }
  for (int j = 0; j < m.armDofs(); ++j) state_.tau[static_cast<std::size_t>(j)] = out.tau[m.n_base + j];
  for (int i = 0; i < 3; ++i) state_.base_reference_rate[static_cast<std::size_t>(i)] = nominal_base_rate_[i];
  for (int i = 0; i < 3; ++i) state_.base_velocity[static_cast<std::size_t>(i)] = out.base_twist[i];
  const Mat6& K = ctl_.active().config().impedance.K;
  const Mat6& D = ctl_.active().damping();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      state_.stiffness[static_cast<std::size_t>(6 * r + c)] = K(r, c);
      state_.damping[static_cast<std::size_t>(6 * r + c)] = D(r, c);
    }
  state_.limits = out.limits;
  state_.safe_output = out.safe_output;
  state_.status = toString(out.status);
  state_.fault = out.fault;
  state_.speed_scaling = scaling_;
  state_.speed_limit = limit_;
  state_.time_rate = pathActive() || reaction_.active() ? clock_.rate() : 0.0;
  state_.trajectory_active = pathActive();
  state_.cycles = cycles_;
  state_.missed_cycles = missed_;
  state_.input_stamp = input_stamp_;
  state_.cycle_time = cycle_time_;
  for (std::size_t i = 0; i < 6; ++i) state_.external_wrench[i] = out.external_wrench[static_cast<Eigen::Index>(i)];
  state_.external_wrench_valid = out.external_wrench_valid;
  state_.collision = out.collision;
  const int j = out.collision_joint;
  state_.collision_joint = out.collision && j >= 0 && j < m.nv ? m.joint_names[static_cast<std::size_t>(j)].c_str() : "";
  state_.collision_ratio = out.collision_ratio;
  state_.expected_interaction = expected_;
  state_.reaction = collision_seen_ ? toString(reaction_.config().kind) : "";
}

}  // namespace omniwbc::ros_adapter
