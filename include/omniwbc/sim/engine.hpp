#pragma once
// The physics the Simulator runs on (docs/simulator.md, docs/mujoco.md): the
// built-in Plant, or MuJoCo with mecanum rollers (omniwbc_mujoco). The state
// it reports is in omniwbc's coordinates q = [x_v, y_v, phi_v, q_a] whatever
// the engine's own are.
#include <cstddef>
#include <memory>
#include <string>

#include "omniwbc/core/status.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// A disturbance at this instant: a force and moment (S, at the point) on a
/// point given in the body frame of omniwbc body `body`.
struct AppliedWrench {
  int body = -1;
  Vec3 point = Vec3::Zero();
  Vec6 wrench = Vec6::Zero();
};

/// What the controller sends in one plant step, and the disturbances.
struct EngineInput {
  const Eigen::VectorXd& tau;            ///< nv: arm rows are the motor torques; base rows for a torque base
  const Eigen::Vector3d& base_velocity;  ///< commanded base rates in S (the built-in base loop)
  const Eigen::VectorXd& wheel_speeds;   ///< commanded wheel speeds, rad/s (MuJoCo's wheel servos)
  const Eigen::VectorXd& tau_ext;        ///< nv: the disturbances as J^T F on omniwbc's model of the truth
  const AppliedWrench* wrenches = nullptr;  ///< the same disturbances as wrenches (engines with their own bodies)
  std::size_t n_wrenches = 0;              ///< entries of wrenches
  /// s since the controller last sent the base command (base_velocity,
  /// wheel_speeds): beyond PlantConfig::base_command_timeout the engine's base
  /// command watchdog brings the base to rest (docs/reliability.md).
  double base_command_age = 0.0;
};

/// The robot's contacts with the scenario's obstacles in the last step
/// (engines with bodies: MuJoCo; docs/collision.md).
struct ContactReading {
  double force = 0;   ///< the total normal force on the obstacles, N
  double power = 0;   ///< sum of F_n v_n over the contacts: the power the robot puts into them, W
  int obstacle = -1;  ///< the obstacle (Scenario::obstacles index) with the largest force; -1: no contact
  int body = -1;      ///< the robot's body (omniwbc index; wheels and shell: the chassis) in that contact
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual const char* name() const noexcept = 0;
  /// Sets the state (nv each); InvalidSize / NonFinite otherwise.
  virtual Status reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) noexcept = 0;
  /// One plant step. NonFinite when the physics diverged; faultMessage() says how.
  virtual Status step(const EngineInput& in) noexcept = 0;
  /// Ground truth, in omniwbc coordinates.
  virtual const Eigen::VectorXd& q() const noexcept = 0;
  virtual const Eigen::VectorXd& qd() const noexcept = 0;
  /// What the robot's own sensors report (e.g. the base pose from wheel
  /// odometry); the truth by default. The Sensor model is applied on top.
  virtual const Eigen::VectorXd& sensedQ() const noexcept { return q(); }
  virtual const Eigen::VectorXd& sensedQd() const noexcept { return qd(); }
  /// Plant steps in which an arm joint hit its speed limit.
  virtual long velocityClips() const noexcept { return 0; }
  /// The joint torques the engine applied in its last step (after its own torque
  /// limits), as a robot's joint torque sensors measure them; null: not known.
  virtual const Eigen::VectorXd* appliedTorque() const noexcept { return nullptr; }
  /// Contacts with the scenario's obstacles in the last step (none by default).
  virtual ContactReading contact() const noexcept { return {}; }
  /// Why the last step failed ("" if it did not).
  virtual std::string faultMessage() const { return {}; }
};

}  // namespace omniwbc
