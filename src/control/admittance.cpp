#include "omniwbc/control/admittance.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc {

Status admittanceAcceleration(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const Eigen::Vector3d& tau_v, Eigen::Vector3d& qdd_cmd,
                              const Eigen::Vector3d& damping_force) noexcept {
  qdd_cmd.setZero();
  if (model.n_base != Model::kBaseDofs || qd.size() != model.nv) return Status::InvalidSize;
  if (!qd.allFinite()) return Status::NonFinite;
  return admittanceAccelerationFrom(data, data.C.topLeftCorner<3, 3>() * qd.head<3>(), tau_v, qdd_cmd, damping_force);
}

Status admittanceAccelerationFrom(const Data& data, const Eigen::Vector3d& coriolis_v, const Eigen::Vector3d& tau_v,
                                  Eigen::Vector3d& qdd_cmd, const Eigen::Vector3d& damping_force) noexcept {
  qdd_cmd.setZero();
  if (data.M.rows() < 3) return Status::InvalidSize;
  if (!tau_v.allFinite() || !coriolis_v.allFinite() || !damping_force.allFinite()) return Status::NonFinite;
  const Eigen::Matrix3d Mb = data.M.topLeftCorner<3, 3>();  // M_v + M_a,up
  const Eigen::Vector3d rhs = tau_v - coriolis_v - damping_force;
  const Eigen::LLT<Eigen::Matrix3d> llt(Mb);
  if (llt.info() != Eigen::Success) return Status::Singular;
  qdd_cmd = llt.solve(rhs);  // eq. 3.13
  return Status::Ok;
}

BaseAdmittance::BaseAdmittance(const Model&) {}

std::uint32_t BaseAdmittance::step(double phi, const Eigen::Vector3d& qdd_cmd, double dt,
                                   const BaseCommandLimits& limits) noexcept {
  std::uint32_t flags = 0;
  if (!qdd_cmd.allFinite() || !(dt > 0) || !std::isfinite(phi)) return flags;
  Eigen::Vector3d a_V = bodyTwistFromBaseRates(phi, qdd_cmd);
  for (int i = 0; i < 3; ++i)
    if (std::abs(a_V[i]) > limits.a_max[i]) {
      a_V[i] = std::copysign(limits.a_max[i], a_V[i]);
      flags |= kBaseAccelerationClipped;
    }
  Eigen::Vector3d v_V = bodyTwistFromBaseRates(phi, qd_cmd_) + dt * a_V;
  for (int i = 0; i < 3; ++i)
    if (std::abs(v_V[i]) > limits.v_max[i]) {
      v_V[i] = std::copysign(limits.v_max[i], v_V[i]);
      flags |= kBaseVelocityClipped;
    }
  qd_cmd_ = baseRatesFromBodyTwist(phi, v_V);
  return flags;
}

std::uint32_t BaseAdmittance::limitLead(const Eigen::Vector3d& qd_v, const Eigen::Vector2d& lead_max) noexcept {
  if (!qd_v.allFinite()) return 0;
  std::uint32_t flags = 0;
  const Eigen::Vector2d lead = qd_cmd_.head<2>() - qd_v.head<2>();
  if (lead.norm() > lead_max[0]) {
    qd_cmd_.head<2>() = qd_v.head<2>() + lead * (lead_max[0] / lead.norm());
    flags |= kBaseCommandLeadClipped;
  }
  if (std::abs(qd_cmd_[2] - qd_v[2]) > lead_max[1]) {
    qd_cmd_[2] = qd_v[2] + std::copysign(lead_max[1], qd_cmd_[2] - qd_v[2]);
    flags |= kBaseCommandLeadClipped;
  }
  return flags;
}

Eigen::Vector3d BaseAdmittance::bodyTwist(double phi) const noexcept {
  return bodyTwistFromBaseRates(phi, qd_cmd_);
}

Eigen::Vector3d BaseAdmittance::dampingForce(double phi, const Eigen::Vector3d& damping_V) const noexcept {
  return baseRatesFromBodyTwist(phi, damping_V.cwiseProduct(bodyTwistFromBaseRates(phi, qd_cmd_)));
}

Status BaseAdmittance::wheelSpeeds(const Model& model, double phi, Eigen::Ref<Eigen::VectorXd> out) const noexcept {
  return wheelSpeedsFromBaseRates(model, phi, qd_cmd_, out);
}

ArmAdmittance::ArmAdmittance(const Model& model)
    : q_cmd_(Eigen::VectorXd::Zero(model.armDofs())), qd_cmd_(Eigen::VectorXd::Zero(model.armDofs())),
      rhs_(Eigen::VectorXd::Zero(model.armDofs())), llt_(model.armDofs()) {}

void ArmAdmittance::reset(const Eigen::Ref<const Eigen::VectorXd>& q_a,
                          const Eigen::Ref<const Eigen::VectorXd>& qd_a) noexcept {
  if (q_a.size() == q_cmd_.size()) q_cmd_ = q_a;
  if (qd_a.size() == qd_cmd_.size()) qd_cmd_ = qd_a;
}

std::uint32_t ArmAdmittance::step(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& tau_a,
                                  double dt) noexcept {
  const int o = model.n_base, n = model.armDofs();
  std::uint32_t flags = 0;
  if (tau_a.size() != n || !tau_a.allFinite() || !(dt > 0)) return flags;
  llt_.compute(data.M.block(o, o, n, n));
  if (llt_.info() != Eigen::Success) return flags;
  rhs_ = tau_a - data.bias.segment(o, n);
  llt_.solveInPlace(rhs_);  // qdd_a
  for (int i = 0; i < n; ++i) {
    const JointLimits& l = model.limits[o + i];
    double v = qd_cmd_[i] + dt * rhs_[i];
    if (std::abs(v) > l.qd_max) {
      v = std::copysign(l.qd_max, v);
      flags |= kArmVelocityClipped;
    }
    double p = q_cmd_[i] + dt * v;
    if (p < l.q_min || p > l.q_max) {
      p = std::clamp(p, l.q_min, l.q_max);
      v = 0;
      flags |= kArmPositionClipped;
    }
    qd_cmd_[i] = v;
    q_cmd_[i] = p;
  }
  return flags;
}

}  // namespace omniwbc
