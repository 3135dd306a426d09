#include "omniwbc/sim/plant.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc {

Plant::Plant(ModelPtr model, PlantConfig config) : Plant(modelOf(model, "Plant"), model, config) {}

Plant::Plant(const Model& model, ModelPtr owner, PlantConfig config)
    : owner_(std::move(owner)), model_(model), cfg_(config), data_(model), q_(Eigen::VectorXd::Zero(model.nv)),
      qd_(Eigen::VectorXd::Zero(model.nv)), tau_applied_(Eigen::VectorXd::Zero(model.nv)),
      qd_next_(Eigen::VectorXd::Zero(model.nv)), rhs_(Eigen::VectorXd::Zero(model.armDofs())),
      rhs_clip_(Eigen::VectorXd::Zero(model.nv)),
      arm_llt_(model.armDofs()) {
  if (!(cfg_.dt > 0) || !std::isfinite(cfg_.dt)) throw Error("plant.dt", "must be positive");
  if (cfg_.base_drive == BaseDrive::Velocity && !(cfg_.base_time_constant > 0))
    throw Error("plant.base_time_constant", "must be positive");
  if (!(cfg_.divergence_speed > 0)) throw Error("plant.divergence_speed", "must be positive");
  if (!(cfg_.base_command_timeout > 0)) throw Error("plant.base_command_timeout", "must be positive");
  if (!cfg_.base_stop_deceleration.allFinite() || !(cfg_.base_stop_deceleration.array() > 0).all())
    throw Error("plant.base_stop_deceleration", "must be positive");
}

double baseStopFactor(const Eigen::Vector3d& twist, const Eigen::Vector3d& decel, double dt) noexcept {
  // The largest uniform reduction s |v_i| <= a_i dt on every axis: the twist
  // keeps its direction and the slowest axis to stop sets the pace.
  double s = 1.0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(twist[i]) > 0) s = std::min(s, decel[i] * dt / std::abs(twist[i]));
  return std::isfinite(s) ? 1.0 - s : 0.0;
}

Status Plant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  if (q.size() != model_.nv || qd.size() != model_.nv) return Status::InvalidSize;
  if (!q.allFinite() || !qd.allFinite()) return Status::NonFinite;
  q_ = q;
  qd_ = qd;
  v_watchdog_ = model_.n_base == 3 ? Eigen::Vector3d(qd.head<3>()) : Eigen::Vector3d::Zero();
  t_ = 0;
  have_M_ = false;
  velocity_clips_ = 0;
  return Status::Ok;
}

Status Plant::step(const Eigen::Ref<const Eigen::VectorXd>& tau, const Eigen::Vector3d& v_cmd,
                   const Eigen::Ref<const Eigen::VectorXd>& tau_ext) noexcept {
  return step(tau, v_cmd, tau_ext, 0.0);
}

Status Plant::step(const Eigen::Ref<const Eigen::VectorXd>& tau, const Eigen::Vector3d& v_in,
                   const Eigen::Ref<const Eigen::VectorXd>& tau_ext, double base_command_age) noexcept {
  const int nv = model_.nv, nb = model_.n_base;
  if (tau.size() != nv || tau_ext.size() != nv) return Status::InvalidSize;
  if (!tau.allFinite() || !tau_ext.allFinite() || !v_in.allFinite()) return Status::NonFinite;
  // The base command watchdog (PlantConfig::base_command_timeout): a fresh
  // command is followed; a stale one is replaced by the held command slowed to
  // rest at base_stop_deceleration (applied to the twist in V, rates in S).
  if (!(base_command_age > cfg_.base_command_timeout)) {
    v_watchdog_ = v_in;
  } else if (nb == 3) {
    v_watchdog_ *= baseStopFactor(bodyTwistFromBaseRates(q_[2], v_watchdog_), cfg_.base_stop_deceleration, cfg_.dt);
  }
  const Eigen::Vector3d& v_cmd = v_watchdog_;
  tau_applied_ = tau;
  for (int j = nb; j < nv && cfg_.torque_limits; ++j)
    tau_applied_[j] = std::clamp(tau_applied_[j], -model_.limits[j].tau_max, model_.limits[j].tau_max);
  if (nb > 0 && cfg_.base_drive == BaseDrive::Velocity) {
    // The base's own velocity loop: a force proportional to the velocity error,
    // scaled by the base inertia so that every axis responds with T_b. The
    // inertia is the one of the previous step's forward dynamics (1 ms old; it
    // changes little, and this saves a second CRBA per step).
    if (!have_M_)
      if (Status s = crba(model_, data_, q_); s != Status::Ok) return s;
    tau_applied_.head(nb).noalias() = cfg_.base_gain_scale.head(nb).asDiagonal() * data_.M.topLeftCorner(nb, nb) *
                                      ((v_cmd.head(nb) - qd_.head(nb)) / cfg_.base_time_constant);
  }
  if (nb > 0 && cfg_.base_drive == BaseDrive::Locked) {
    // M_a qdd_a = tau_a + tau_ext,a - b_a with qd_v = qdd_v = 0.
    qd_.head(nb).setZero();
    tau_applied_.head(nb).setZero();
    const int na = nv - nb;
    if (Status s = crba(model_, data_, q_); s != Status::Ok) return s;
    if (Status s = nonLinearEffects(model_, data_, q_, qd_); s != Status::Ok) return s;
    arm_llt_.compute(data_.M.bottomRightCorner(na, na));
    if (arm_llt_.info() != Eigen::Success) return Status::Singular;
    rhs_ = tau_applied_.tail(na) + tau_ext.tail(na) - data_.bias.tail(na);
    arm_llt_.solveInPlace(rhs_);
    data_.qdd.setZero();
    data_.qdd.tail(na) = rhs_;
  } else if (Status s = forwardDynamics(model_, data_, q_, qd_, tau_applied_, tau_ext); s != Status::Ok) {
    return s;
  }
  have_M_ = cfg_.base_drive != BaseDrive::Locked;
  // Semi-implicit Euler: velocity first, then position with the new velocity.
  qd_next_ = qd_ + cfg_.dt * data_.qdd;
  if (!qd_next_.allFinite() || qd_next_.cwiseAbs().maxCoeff() > cfg_.divergence_speed) return Status::NonFinite;
  if (cfg_.velocity_limits) {
    bool clipped = false;
    for (int j = nb; j < nv; ++j) {
      const double lim = model_.limits[j].qd_max;
      if (std::abs(qd_next_[j]) > lim) {
        rhs_clip_[j] = std::copysign(lim, qd_next_[j]) - qd_next_[j];
        qd_next_[j] = std::copysign(lim, qd_next_[j]);
        clipped = true;
      }
    }
    if (clipped) {
      ++velocity_clips_;
      // The drive holds its speed limit with a torque of its own: the impulse
      // M (qd_clipped - qd) over the step, part of what a joint torque sensor
      // measures (appliedTorque()), so the momentum balance stays exact.
      tau_applied_.noalias() += data_.M * (rhs_clip_ / cfg_.dt);
      rhs_clip_.setZero();
    }
  }
  qd_ = qd_next_;
  q_ += cfg_.dt * qd_;
  t_ += cfg_.dt;
  return Status::Ok;
}

}  // namespace omniwbc
