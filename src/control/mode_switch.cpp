#include "omniwbc/control/mode_switch.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {

namespace {
/// The configuration of one mode from the starting one: the task frame given
/// applies to the start mode and to the other mode of the same kind (arm and
/// whole share the tool); the base-following posture is the whole body's only.
/// Whole mode from a base or arm start gets the posture task it needs (issue
/// 15: every coordinate damped): on, and the default kd (and kp, if none) of
/// applyDefaultPostureGains where the start gave 0.
ControllerConfig configFor(ControllerConfig c, Bodies mode, const Model& model) {
  const bool same_kind = (c.mode == Bodies::Base) == (mode == Bodies::Base);
  if (!same_kind) c.frame = -1;
  if (mode != Bodies::Whole) c.posture.base_follows_task = false;
  if (mode == Bodies::Whole && c.mode != Bodies::Whole) {
    PostureGains d = c.posture;
    applyDefaultPostureGains(model, d);
    const bool none = c.posture.kp.size() == 0 && c.posture.kd.size() == 0;
    if (!c.posture.enabled || none) {
      c.posture.kp = d.kp;
      c.posture.kd = d.kd;
      c.posture.base_follows_task = d.base_follows_task;
    } else if (c.posture.kd.size() == model.nv) {
      for (int i = 0; i < model.nv; ++i)
        if (!(c.posture.kd[i] > 0)) c.posture.kd[i] = d.kd[i];
    }
    c.posture.enabled = true;
  }
  c.mode = mode;
  return c;
}
}  // namespace

ModeSwitchingController::ModeSwitchingController(ModelPtr model, ControllerConfig config, double blend_time)
    : mode_(config.mode), blend_time_(blend_time) {
  if (!(std::isfinite(blend_time) && blend_time > 0))
    throw Error("mode switch", cat("blend_time must be positive, not ", blend_time));
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole}) {
    if (b == config.mode) {
      ctl_[index(b)] = std::make_unique<Controller>(model, configFor(config, b, *model));
      continue;
    }
    try {  // a mode the robot or the configuration cannot have (no arm, a velocity arm for Base)
      ctl_[index(b)] = std::make_unique<Controller>(model, configFor(config, b, *model));
    } catch (const Error& e) {
      unavailable_[index(b)] = e.what();
    }
  }
  blend_cycles_ = std::max(1L, std::lround(blend_time / active().config().dt));
  out_ = active().output();
}

double ModeSwitchingController::blendWeight() const noexcept {
  if (from_ < 0) return 1.0;
  const double t = std::clamp(static_cast<double>(elapsed_) / static_cast<double>(blend_cycles_), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

Status ModeSwitchingController::requestMode(Bodies mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  if (mode == mode_) return Status::Ok;
  if (from_ >= 0 || !ctl_[index(mode)]) return Status::NotAvailable;
  const int nv = active().model().nv;
  if (q.size() != nv || qd.size() != nv) return Status::InvalidSize;
  if (!q.allFinite() || !qd.allFinite()) return Status::NonFinite;
  at(mode).reset(q, qd);
  if (!ran_) {  // before the first cycle there is no command to blend from
    mode_ = mode;
    out_ = active().output();
    return Status::Ok;
  }
  from_ = index(mode_);
  held_ = last_desired_;  // the outgoing controller holds where its set point was
  held_.v.setZero();
  held_.w.setZero();
  held_.a.setZero();
  held_.alpha.setZero();
  mode_ = mode;
  elapsed_ = 0;
  return Status::Ok;
}

Status ModeSwitchingController::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd, const DesiredPose& desired,
                                       const Vec6* wrench_ext) noexcept {
  Controller& now = at(mode_);
  const Status s = now.update(q, qd, desired, wrench_ext);
  last_desired_ = desired;
  ran_ = true;
  if (from_ >= 0) {
    Controller& old = *ctl_[from_];
    ++elapsed_;
    // The outgoing law failing, or the incoming one in its safe output: no blend.
    if (elapsed_ >= blend_cycles_ || s != Status::Ok || old.update(q, qd, held_, wrench_ext) != Status::Ok)
      from_ = -1;
    else
      blendOutputs(old.output(), now.output(), blendWeight());
  }
  if (from_ < 0) out_ = now.output();  // fixed sizes: no allocation
  return s;
}

void ModeSwitchingController::blendOutputs(const ControllerOutput& old, const ControllerOutput& now,
                                           double a) noexcept {
  out_ = now;
  out_.tau = (1.0 - a) * old.tau + a * now.tau;
  out_.base_acceleration = (1.0 - a) * old.base_acceleration + a * now.base_acceleration;
  out_.base_velocity = (1.0 - a) * old.base_velocity + a * now.base_velocity;
  out_.base_twist = (1.0 - a) * old.base_twist + a * now.base_twist;
  out_.wheel_speeds = (1.0 - a) * old.wheel_speeds + a * now.wheel_speeds;
  out_.arm_velocity = (1.0 - a) * old.arm_velocity + a * now.arm_velocity;
  out_.arm_position = (1.0 - a) * old.arm_position + a * now.arm_position;
  out_.limits = old.limits | now.limits;
}

void ModeSwitchingController::holdSafe(const char* reason) noexcept {
  from_ = -1;
  at(mode_).holdSafe(reason);
  out_ = active().output();
}

void ModeSwitchingController::holdSafe(const char* reason, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  from_ = -1;
  at(mode_).holdSafe(reason, q, qd);
  out_ = active().output();
}

void ModeSwitchingController::reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  from_ = -1;
  at(mode_).reset(q, qd);
}

Status ModeSwitchingController::setStiffness(const Mat6& K) noexcept {
  if (const Status s = checkStiffness(K); s != Status::Ok) return s;  // then every controller takes it
  for (const auto& c : ctl_)
    if (c) (void)c->setStiffness(K);
  return Status::Ok;
}

void ModeSwitchingController::setMeasuredTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  for (const auto& c : ctl_)
    if (c) c->setMeasuredTorque(tau);
}

void ModeSwitchingController::setExpectedInteraction(bool expected) noexcept {
  for (const auto& c : ctl_)
    if (c) c->setExpectedInteraction(expected);
}

void ModeSwitchingController::clearCollision() noexcept {
  for (const auto& c : ctl_)
    if (c) c->clearCollision();
}

void ModeSwitchingController::setBaseBrake(bool on) noexcept {
  for (const auto& c : ctl_)
    if (c) c->setBaseBrake(on);
}

void ModeSwitchingController::backOffBase(const Eigen::Vector2d& displacement, double speed) noexcept {
  for (const auto& c : ctl_)
    if (c) c->backOffBase(displacement, speed);
}

Status ModeSwitchingController::setDampingRatio(const Vec6& xi) noexcept {
  for (const auto& c : ctl_)  // the same checks everywhere: the first refusal changes nothing
    if (c)
      if (const Status s = c->setDampingRatio(xi); s != Status::Ok) return s;
  return Status::Ok;
}

Status ModeSwitchingController::setPostureGains(const Eigen::Ref<const Eigen::VectorXd>& kp,
                                                const Eigen::Ref<const Eigen::VectorXd>& kd) noexcept {
  // Whole mode first: it checks the most (every kd > 0), so a refusal changes nothing.
  for (const Bodies b : {Bodies::Whole, Bodies::Arm, Bodies::Base})
    if (ctl_[index(b)])
      if (const Status s = ctl_[index(b)]->setPostureGains(kp, kd); s != Status::Ok) return s;
  return Status::Ok;
}

Status ModeSwitchingController::setPosture(const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept {
  for (const auto& c : ctl_)
    if (c)
      if (const Status s = c->setPosture(q_desired); s != Status::Ok) return s;
  return Status::Ok;
}

}  // namespace omniwbc
