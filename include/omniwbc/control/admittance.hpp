#pragma once
// Admittance interface (section 3.3.2): the base torques of the impedance law
// become a base velocity command for a velocity-controlled mecanum base, and
// the arm torques a velocity or position command for an arm without a torque
// interface (thesis 5.2.3). Allocation-free.
#include <cstdint>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

/// First stage (eq. 3.13): the base acceleration that the base torques tau_v
/// (3 entries) would produce in free motion with the arm held,
/// qdd_v,cmd = (M_v + M_a,up)^-1 (tau_v - C_v qd_v - D_virt qd_v,cmd), with the
/// base block of data.C (coriolisMatrix) and an optional virtual damping term
/// (`damping_force`, 3 entries in S, 0 for the thesis' law).
/// Needs crba/computeAllTerms and coriolisMatrix.
Status admittanceAcceleration(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const Eigen::Vector3d& tau_v, Eigen::Vector3d& qdd_cmd,
                              const Eigen::Vector3d& damping_force = Eigen::Vector3d::Zero()) noexcept;

/// The same with the Coriolis term given: coriolis_v = C_v qd_v (3 entries,
/// e.g. the base rows of coriolisProduct(model, data, [qd_v; 0])). Needs M.
Status admittanceAccelerationFrom(const Data& data, const Eigen::Vector3d& coriolis_v, const Eigen::Vector3d& tau_v,
                                  Eigen::Vector3d& qdd_cmd,
                                  const Eigen::Vector3d& damping_force = Eigen::Vector3d::Zero()) noexcept;

/// Limits of the base command, per axis of V (v_x, v_y, omega_z).
struct BaseCommandLimits {
  Eigen::Vector3d v_max = Eigen::Vector3d::Constant(1e9);  ///< m/s, m/s, rad/s
  Eigen::Vector3d a_max = Eigen::Vector3d::Constant(1e9);  ///< m/s^2, m/s^2, rad/s^2
  /// Anti-windup: how far the command may lead the measured base velocity
  /// (planar m/s, yaw rad/s). A base that does not follow (blocked, its command
  /// stream lost) would otherwise wind the integrated command up and, once free,
  /// start at that speed. Well above a velocity loop's lag (a T_b: 0.1 m/s at
  /// 2 m/s^2 and 0.05 s) and the gap a mode switch's outgoing law opens while it
  /// holds its set point (at 0.4 m/s the blend's torque rate grows: ModeSwitch tests).
  Eigen::Vector2d lead_max = Eigen::Vector2d(0.5, 1.0);
};

/// Which limit clipped, as bits of ControllerOutput::limits.
enum LimitFlag : std::uint32_t {
  kTorqueClipped = 1u << 0,
  kTorqueRateClipped = 1u << 1,
  kBaseVelocityClipped = 1u << 2,
  kBaseAccelerationClipped = 1u << 3,
  kArmVelocityClipped = 1u << 4,
  kArmPositionClipped = 1u << 5,
  kBaseCommandLeadClipped = 1u << 6,  ///< the base command held within lead_max of the measured velocity
};

/// Second stage: integrates the commanded base acceleration into the base
/// velocity command (rates in S), clipped in V's axes, and the wheel speeds.
class BaseAdmittance {
 public:
  explicit BaseAdmittance(const Model& model);
  /// Starts from a velocity (e.g. the measured one), rates in S.
  void reset(const Eigen::Vector3d& qd_v = Eigen::Vector3d::Zero()) noexcept { qd_cmd_ = qd_v; }
  /// qd_cmd += dt qdd_cmd with the acceleration and velocity limits in V at yaw phi.
  /// Returns the LimitFlag bits that clipped.
  std::uint32_t step(double phi, const Eigen::Vector3d& qdd_cmd, double dt, const BaseCommandLimits& limits) noexcept;
  /// The anti-windup of BaseCommandLimits::lead_max: the command (rates in S)
  /// pulled back to within lead_max of the measured rates qd_v (the planar part
  /// as a vector, the yaw rate on its own). Returns kBaseCommandLeadClipped if it did.
  std::uint32_t limitLead(const Eigen::Vector3d& qd_v, const Eigen::Vector2d& lead_max) noexcept;
  const Eigen::Vector3d& velocity() const noexcept { return qd_cmd_; }  ///< in S
  Eigen::Vector3d bodyTwist(double phi) const noexcept;                 ///< in V
  /// Virtual damping force in S for damping coefficients in V's axes: R diag(d) R^T qd_cmd.
  Eigen::Vector3d dampingForce(double phi, const Eigen::Vector3d& damping_V) const noexcept;
  /// Wheel speed commands for the current velocity command (NotAvailable without wheels).
  Status wheelSpeeds(const Model& model, double phi, Eigen::Ref<Eigen::VectorXd> out) const noexcept;

 private:
  Eigen::Vector3d qd_cmd_ = Eigen::Vector3d::Zero();
};

/// Arm velocity/position interface (thesis 5.2.3): qdd_a = M_a^-1 (tau_a - b_a)
/// with b = C qd + g (data.bias), integrated to a velocity and a position command
/// within the joint limits. Returns the LimitFlag bits that clipped.
class ArmAdmittance {
 public:
  explicit ArmAdmittance(const Model& model);
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q_a, const Eigen::Ref<const Eigen::VectorXd>& qd_a) noexcept;
  std::uint32_t step(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& tau_a,
                     double dt) noexcept;
  const Eigen::VectorXd& velocity() const noexcept { return qd_cmd_; }
  const Eigen::VectorXd& position() const noexcept { return q_cmd_; }

 private:
  Eigen::VectorXd q_cmd_, qd_cmd_, rhs_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace omniwbc
