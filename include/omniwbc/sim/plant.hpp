#pragma once
// The simulated robot: the project's whole-body forward dynamics (eq. 3.1)
// integrated by semi-implicit (symplectic) Euler, with the base driven like a
// real velocity-controlled base, by a low-level velocity loop on the base
// command, or (for comparison with the thesis' Simulink runs) by torque.
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

enum class BaseDrive {
  Velocity,  ///< tau_v = (M_v + M_a,up) / T_b (v_cmd - qd_v): a first-order loop of time constant T_b
  Torque,    ///< tau_v is applied as it is (an ideal torque-controlled base)
  Locked,    ///< the base does not move (qd_v = 0); only the arm is integrated
};

struct PlantConfig {
  double dt = 1e-3;                 ///< integration step, s
  BaseDrive base_drive = BaseDrive::Velocity;
  double base_time_constant = 0.05; ///< T_b of the velocity loop, s
  bool torque_limits = true;        ///< clip arm torques to the model's tau_max
  bool velocity_limits = true;      ///< the arm drives saturate at the model's qd_max
  double divergence_speed = 100.0;  ///< |qd_i| above this (m/s or rad/s) counts as divergence
  /// The velocity loop's gain per base axis relative to the simulated inertia: a
  /// loop tuned for the controller's model drives a heavier true robot with
  /// M_nominal / M_true of the force it needs (Simulator sets it from ModelError).
  Eigen::Vector3d base_gain_scale = Eigen::Vector3d::Ones();
  /// The base's command watchdog (docs/reliability.md, "Faults in the loop"), as
  /// a mobile base's own controller has one (a cmd_vel timeout): a base command
  /// older than this (EngineInput::base_command_age, s) is replaced by one that
  /// goes to rest at base_stop_deceleration. Both engines (built-in: the base
  /// rates of the velocity loop; MuJoCo: the wheel speed commands).
  double base_command_timeout = 0.1;
  /// The watchdog's deceleration of the body twist (v_x, v_y in m/s^2, omega_z
  /// in rad/s^2, axes of V); the twist keeps its direction, so it is at rest
  /// after max_i |v_i| / a_i.
  Eigen::Vector3d base_stop_deceleration = Eigen::Vector3d(1.0, 1.0, 2.0);
};

/// One step of the base command watchdog: the factor (in [0, 1)) that scales a
/// held body twist (V axes) so that no axis slows by more than decel_i dt in
/// the step (0 once the twist is within one step of rest).
double baseStopFactor(const Eigen::Vector3d& twist, const Eigen::Vector3d& decel, double dt) noexcept;

class Plant {
 public:
  /// Throws omniwbc::Error for a non-positive dt or time constant.
  Plant(ModelPtr model, PlantConfig config = {});

  /// Sets the state (nv each); InvalidSize / NonFinite otherwise.
  Status reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;

  /// One step of dt: the arm rows of tau are the actuator torques; the base rows
  /// are used only with BaseDrive::Torque; base_velocity_cmd (rates in S) only with
  /// BaseDrive::Velocity; tau_ext (nv) the generalized external forces (J^T F).
  /// Returns NonFinite if the state diverged (NaN, or a speed above divergence_speed);
  /// the state is then left at the last finite values.
  Status step(const Eigen::Ref<const Eigen::VectorXd>& tau, const Eigen::Vector3d& base_velocity_cmd,
              const Eigen::Ref<const Eigen::VectorXd>& tau_ext) noexcept;
  /// The same with the age of the base command (s since the controller sent
  /// it): beyond config().base_command_timeout the watchdog brings the base to rest.
  Status step(const Eigen::Ref<const Eigen::VectorXd>& tau, const Eigen::Vector3d& base_velocity_cmd,
              const Eigen::Ref<const Eigen::VectorXd>& tau_ext, double base_command_age) noexcept;
  /// The base rates (S) the velocity loop followed in the last step (the watchdog's when it acted).
  const Eigen::Vector3d& baseCommandApplied() const noexcept { return v_watchdog_; }

  const Eigen::VectorXd& q() const noexcept { return q_; }
  const Eigen::VectorXd& qd() const noexcept { return qd_; }
  const Eigen::VectorXd& qdd() const noexcept { return data_.qdd; }
  /// incl. the base loop and, when a joint hits its speed limit, the drive's
  /// limiting torque M (qd_limited - qd) / dt
  const Eigen::VectorXd& appliedTorque() const noexcept { return tau_applied_; }
  double time() const noexcept { return t_; }
  long velocityClips() const noexcept { return velocity_clips_; }  ///< steps a joint hit its speed limit
  const PlantConfig& config() const noexcept { return cfg_; }
  Data& data() noexcept { return data_; }

 private:
  Plant(const Model& model, ModelPtr owner, PlantConfig config);
  ModelPtr owner_;
  const Model& model_;
  PlantConfig cfg_;
  Data data_;
  Eigen::VectorXd q_, qd_, tau_applied_, qd_next_, rhs_, rhs_clip_;
  Eigen::LLT<Eigen::MatrixXd> arm_llt_;
  double t_ = 0;
  bool have_M_ = false;
  long velocity_clips_ = 0;  // data_.M is from the last step's forward dynamics
  Eigen::Vector3d v_watchdog_ = Eigen::Vector3d::Zero();  // the base command the watchdog holds and slows
};

}  // namespace omniwbc
