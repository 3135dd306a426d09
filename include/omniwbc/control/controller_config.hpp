#pragma once
// Configuration of the whole-body impedance controller (section 3.3), chosen
// when the controller is built; the posture and the gains can change at run time.
#include <optional>

#include "omniwbc/control/admittance.hpp"
#include "omniwbc/dynamics/task_space.hpp"

namespace omniwbc {

enum class DampingDesign { Factorization, DoubleDiagonalization };  ///< eqs. 2.67, 2.64
enum class ArmInterface { Torque, Velocity, Position };             ///< what the arm accepts

struct ImpedanceGains {
  Mat6 K = Vec6(800, 800, 800, 60, 60, 60).asDiagonal();  ///< SPD, principal axes constant in D
  Vec6 xi = Vec6::Ones();                                  ///< damping ratio per axis (> 0)
  DampingDesign design = DampingDesign::Factorization;
};

/// The potential-field task of eqs. 3.11-3.12, one entry per coordinate (nv):
/// stiffness kp and damping kd. The thesis only damps the base (base kp = 0).
/// With base_follows_task, the base entries of the posture follow the set
/// point: the base pose at which the arm, in its desired posture, would put the
/// task frame on the desired pose (and that pose's rates), so a base stiffness
/// kp pulls the base along instead of leaving it to drift (docs/control.md).
struct PostureGains {
  bool enabled = true;
  Eigen::VectorXd q_desired;  ///< nv; empty = the first state seen
  Eigen::VectorXd kp, kd;     ///< nv; kp in 1/s^2, kd in 1/s (the gradient is weighted by M, eq. 3.11)
  bool base_follows_task = false;  ///< Whole mode only
};

struct InertiaShaping {
  bool enabled = false;  ///< needs the measured external wrench in every update
  Mat6 Lambda_d = Mat6::Identity();  ///< desired task inertia in D axes, SPD
};

/// The generalized-momentum observer of the external torques on the arm
/// (estimation/momentum_observer.hpp, docs/control.md "External-force observer").
struct ObserverConfig {
  /// Unset: on in whole-body mode (where it makes the whole body yield F/K,
  /// feed_base) and off in base and arm mode; completeConfig fills it in.
  std::optional<bool> enabled;
  double gain = 100.0;           ///< K_O, 1/s, every arm joint (time constant 1/K_O)
  /// Whole mode: the estimated external wrench at the task frame enters the base
  /// admittance (eq. 3.13) as J_v^T F-hat, as if the base were torque-controlled,
  /// so the whole body yields F/K (issue 20); without it only the arm yields.
  bool feed_base = true;
  double wrench_damping = 1e-2;  ///< lambda of the wrench estimate (m), >= 0
  /// Collision detection on the residual (estimation/collision_detector.hpp):
  /// a joint out of its band |r_i| <= threshold_i for `detection_hold` cycles.
  bool detection = false;
  Eigen::VectorXd thresholds;    ///< N m per arm joint; empty: detection_threshold on every joint
  double detection_threshold = 5.0;  ///< N m (the noise floor of the shipped runs: docs/control.md)
  int detection_hold = 2;        ///< cycles
  /// Base collision detection (with `detection`, a robot with a base;
  /// estimation/base_collision_detector.hpp): the measured base velocity
  /// against a first-order model of the base's velocity loop with time
  /// constant base_time_constant (the robot's; the simulator sets its engine's)
  /// fed the commands. base_threshold 0: off (the default): it suits a stiff
  /// base loop (wheel servos, MuJoCo: floor 0.025 m/s); a soft loop is pushed by
  /// the arm's reaction (the built-in T_b = 0.05 s: 0.15 m/s with the thesis gains).
  double base_threshold = 0.0;       ///< m/s
  double base_time_constant = 0.05;  ///< s
};

struct ControllerConfig {
  Bodies mode = Bodies::Whole;  ///< Base (arm held), Arm (base held) or Whole
  int frame = -1;               ///< task frame; -1: the tool for Arm/Whole, V for Base
  double dt = 1e-3;             ///< control period, s
  ImpedanceGains impedance;
  bool feed_forward = true;     ///< Lambda v_t-dot + mu v_t
  PostureGains posture;
  InertiaShaping shaping;
  TaskSpaceOptions task_space;  ///< robust mode near singularities (forced on for Base)
  // Admittance interface of the velocity-controlled base (eq. 3.13).
  BaseCommandLimits base_limits;
  Eigen::Vector3d base_virtual_damping = Eigen::Vector3d::Zero();  ///< N s/m, N s/m, N m s/rad in V; 0 = thesis
  int base_decimation = 1;      ///< the base command is updated every this many cycles
  ArmInterface arm_interface = ArmInterface::Torque;
  bool limit_torque = true;       ///< clip to the model's tau_max
  bool limit_torque_rate = true;  ///< clip to the model's taud_max (1000 Nm/s on the Panda)
  ObserverConfig observer;
};

/// The posture task whole-body mode gets when no gains are given (both kp and kd
/// empty): critically damped, M-weighted gains (eq. 3.11), kp = 400 1/s^2 and
/// kd = 40 1/s on the arm joints, kp = 16 1/s^2 and kd = 8 1/s on the base, and
/// base_follows_task on (the shipped whole-body scenarios' choice): with a fixed
/// base reference the same gains wind the arm up by 6 rad on the thesis' 3 m
/// motion (measured), so the defaults come with base following. q_desired is
/// left as given. docs/control.md, "Defaults of whole-body mode".
void applyDefaultPostureGains(const Model& model, PostureGains& posture);

/// Checks a configuration against a model; throws omniwbc::Error naming the field.
/// Whole-body mode needs the posture task with a positive kd on every coordinate
/// (without it the base-arm self-motion is undamped); empty gains get
/// applyDefaultPostureGains.
/// Fills the defaults (frame, posture vectors) and returns the completed copy.
ControllerConfig completeConfig(const Model& model, ControllerConfig config);

}  // namespace omniwbc
