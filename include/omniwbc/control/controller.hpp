#pragma once
// The whole-body Cartesian impedance controller (section 3.3) as a
// middleware-free class: built once (allocates, may throw), then update() at
// the control rate (allocation-free, exception-free, bounded time).
//
//   tau = tau_imp + tau_n                        (control law under 3.9, 3.11)
//   base rows -> eq. 3.13 -> integrated base velocity -> wheel speeds
//   arm rows  -> torque (or the arm admittance for a velocity/position arm)
//
// Bad input (NaN/Inf state, a non-unit quaternion, a wrong size) gives the safe
// output: base velocity command 0, arm torque = gravity compensation at the
// last valid configuration (the torque-rate limit still applies), and the
// status says why. The controller never emits NaN.
#include <optional>

#include <cstdint>

#include "omniwbc/control/collision_reaction.hpp"
#include "omniwbc/control/controller_config.hpp"
#include "omniwbc/estimation/base_collision_detector.hpp"
#include "omniwbc/estimation/collision_detector.hpp"
#include "omniwbc/estimation/momentum_observer.hpp"
#include "omniwbc/control/pose_error.hpp"
#include "omniwbc/spatial/jacobi_eigen.hpp"

namespace omniwbc {

struct ControllerOutput {
  Eigen::VectorXd tau;              ///< nv; arm rows: the torques to send; base rows: tau_v
  Eigen::Vector3d base_acceleration = Eigen::Vector3d::Zero();  ///< eq. 3.13, rates in S
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();      ///< command, rates in S
  Eigen::Vector3d base_twist = Eigen::Vector3d::Zero();         ///< command, (v_x, v_y, omega_z) in V
  Eigen::VectorXd wheel_speeds;     ///< n_w, rad/s
  Eigen::VectorXd arm_velocity, arm_position;  ///< n_a, for ArmInterface Velocity/Position
  PoseError error;
  Status status = Status::Ok;
  /// With a status other than Ok: the stage that failed ("input q", "task space",
  /// "impedance law", ...) and, for an input, the index of the offending entry (-1 if none).
  const char* fault = "";
  int fault_index = -1;
  std::uint32_t limits = 0;         ///< LimitFlag bits that clipped this cycle
  double condition = 0;             ///< conditioning of Lambda^-1
  bool safe_output = false;         ///< the safe output replaced the law
  /// With ControllerConfig::observer: the estimated external wrench at the task
  /// frame ([force; moment], S axes) and whether it is valid this cycle.
  Vec6 external_wrench = Vec6::Zero();
  bool external_wrench_valid = false;
  /// With observer.detection: a contact was detected (latched until
  /// clearCollision()), the joint whose link is in contact (-1: none) and
  /// max_i |r_i| / threshold_i of this cycle.
  bool collision = false;
  int collision_joint = -1;
  double collision_ratio = 0;
  /// With the base detector: the direction away from the contact on the chassis
  /// (S, unit; zero: none), -r / |r| of its residual r = v_model - v at the
  /// detection: backwards for a blocked front, forwards for a push from behind.
  Eigen::Vector2d base_contact_away = Eigen::Vector2d::Zero();
};

/// The stop reaction's back-off (CollisionReactionConfig::base_back_off) for a
/// detection: base_back_off along ControllerOutput::base_contact_away on a
/// contact isolated to the chassis, else zero (none), for Controller::backOffBase.
Eigen::Vector2d baseBackOffDisplacement(const CollisionReactionConfig& reaction, const ControllerOutput& out) noexcept;

/// A stiffness the controller takes: finite (else NonFinite), symmetric and
/// positive definite (else Singular).
Status checkStiffness(const Mat6& K) noexcept;

class Controller {
 public:
  /// The inputs update() takes: beyond these (finite) it gives the safe output
  /// with Status::OutOfRange and the input named (positions m or rad, rates m/s
  /// or rad/s, wrench N or N m, set-point accelerations m/s^2 or rad/s^2).
  static constexpr double kMaxInputPosition = 1e6, kMaxInputRate = 1e3, kMaxInputWrench = 1e6,
                          kMaxInputAcceleration = 1e6;
  /// Throws omniwbc::Error for a configuration that does not fit the model.
  Controller(ModelPtr model, ControllerConfig config);

  /// One control cycle from the measured state (nv each) and the set point.
  /// wrench_ext: the measured external wrench at the task point ([force; moment]
  /// in S), used by inertia shaping (nullptr = none).
  Status update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                const DesiredPose& desired, const Vec6* wrench_ext = nullptr) noexcept;
  const ControllerOutput& output() const noexcept { return out_; }

  /// The documented safe output without running the law, for a watchdog of the
  /// caller (stale sensors, a lost command stream): base command 0, arm torque =
  /// gravity at the last valid configuration (rate-limited); status NotAvailable
  /// and output().fault = reason (a string that outlives the call).
  void holdSafe(const char* reason) noexcept;
  /// The same when the arm's state is fresh and another input is stale (the
  /// odometry): the arm holds against gravity at q with damping of its joint
  /// rates, tau_a = g_a(q) - M_aa(q) kd_a qd_a (kd of the posture task, 1/s;
  /// 10 /s where it is 0), so a moving arm comes to rest instead of coasting.
  /// A wrong size or a NaN falls back to holdSafe(reason).
  void holdSafe(const char* reason, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;

  /// Restarts the admittance integrators from a measured state (nv each).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  /// reset(q, qd) after a hold (holdSafe): the torque-rate limit goes on from the
  /// hold's last torque, so the first command after it does not jump.
  void resume(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  /// Run-time changes; InvalidSize / NonFinite leave the old values.
  Status setPosture(const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
  Status setStiffness(const Mat6& K) noexcept;
  /// xi per task axis, finite and > 0 (else NonFinite / Singular).
  Status setDampingRatio(const Vec6& xi) noexcept;
  /// The posture task's kp (1/s^2) and kd (1/s), nv each, finite and >= 0 (else
  /// NonFinite); in whole mode every kd > 0 (else Singular: the self-motion needs damping).
  Status setPostureGains(const Eigen::Ref<const Eigen::VectorXd>& kp, const Eigen::Ref<const Eigen::VectorXd>& kd) noexcept;

  /// The joint torques measured since the last update (nv; the arm rows are
  /// used), for the observer: a robot with joint torque sensors (the Panda), or
  /// a simulator's applied torques. Without it, the observer takes the last
  /// commanded torques. Used by the next update() only; a wrong size or a NaN
  /// is ignored (the commanded torques are used).
  void setMeasuredTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept;

  /// Declares an interaction the robot must comply with (a person guiding it, a
  /// planned push): no collision is detected while it is set.
  void setExpectedInteraction(bool expected) noexcept { expected_interaction_ = expected; }
  /// Forgets a latched collision (after the reaction has been handled).
  void clearCollision() noexcept;
  /// The base brake (the stop reaction, docs/collision.md): while on, the base
  /// command goes to rest at the base's acceleration limit instead of following
  /// the admittance (eq. 3.13). Kept through reset().
  void setBaseBrake(bool on) noexcept {
    base_brake_ = on;
    if (!on) back_off_ = false;
  }
  bool baseBrake() const noexcept { return base_brake_; }
  /// The stop reaction's back-off on a base contact (docs/collision.md): with
  /// the brake on, the base command goes `displacement` (m, in S) from the base
  /// position of the next update, rest to rest, at most `speed` m/s and the
  /// base's a_max, the yaw rate to rest; then it rests (the brake): within 5 mm
  /// of the target, or after |displacement| / speed + speed / a_max + 1 s
  /// whatever the base did (blocked behind, odometry jumps). A non-finite input
  /// or a speed <= 0 is ignored (the brake alone).
  void backOffBase(const Eigen::Vector2d& displacement, double speed) noexcept;
  bool backingOff() const noexcept { return back_off_; }

  /// With PostureGains::base_follows_task: the base rates (S) the posture
  /// reference asks for at this set point (the rates of ^S T_V,ref); NaN otherwise.
  Eigen::Vector3d baseReferenceRate(const DesiredPose& desired) const noexcept;

  const ControllerConfig& config() const noexcept { return cfg_; }
  const Model& model() const noexcept { return model_; }
  const Data& data() const noexcept { return data_; }
  const TaskSpace& taskSpace() const noexcept { return ts_; }
  const Mat6& damping() const noexcept { return D_; }  ///< D_d of the last cycle, D axes

 private:
  Status checkSetPoint(const DesiredPose& desired) noexcept;
  Status checkInput(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Vec6* wrench_ext) noexcept;
  Status runLaw(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                const DesiredPose& desired, const Vec6* wrench_ext) noexcept;
  // The stages of runLaw, in order.
  Status modelTerms(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const DesiredPose& desired) noexcept;
  Status feedForward(const Eigen::Ref<const Eigen::VectorXd>& qd, bool admittance_now, Vec6& mu_v, bool& have_cv) noexcept;
  bool nullspaceVelocity(const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  Status primaryTask(const Vec6* wrench_ext, const Vec6& mu_v) noexcept;
  Status secondaryTask(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const DesiredPose& desired) noexcept;
  void assembleTorques(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  Status baseAdmittance(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        bool admittance_now, bool have_cv) noexcept;
  void armInterface() noexcept;
  void observe(const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  Status fail(Status s, const char* stage, int index = -1) noexcept;
  Controller(const Model& model, ModelPtr owner, ControllerConfig config);
  /// arm_torque_set: out_.tau already holds the arm's hold torque (else gravity at q_valid_).
  void safeOutput(Status why, bool arm_torque_set = false) noexcept;
  void limitArmTorques() noexcept;
  Status postureChanged() noexcept;
  void baseReference(const Eigen::Ref<const Eigen::VectorXd>& q, const DesiredPose& desired) noexcept;
  void planarBaseReference(const DesiredPose& desired, Vec3& p_V, double& yaw, Eigen::Vector3d& rate) const noexcept;

  ModelPtr owner_;
  const Model& model_;
  ControllerConfig cfg_;
  Data data_;
  TaskSpace ts_;
  BaseAdmittance base_;
  ArmAdmittance arm_;
  ControllerOutput out_;
  Mat6 D_ = Mat6::Zero(), Lambda_d_inv_ = Mat6::Identity(), K_sqrt_ = Mat6::Zero();
  Eigen::VectorXd tau_sel_, tau_n_, work_, tau_prev_, q_valid_, work_hold_;
  Eigen::VectorXd y_base_, c_base_;  // [qd_v; 0] and C(q, qd) [qd_v; 0] (the admittance, eq. 3.13)
  Eigen::VectorXd q_ref_, qd_ref_;  // posture reference (base entries follow the task)
  SE3 X_VE_posture_;                 // task frame in V with the arm in its desired posture
  WarmSymmetricEigen6 lambda_eigen_; // Lambda^1/2 for the factorization design
  std::optional<MomentumObserver> observer_;  // ControllerConfig::observer
  bool back_off_ = false, back_off_started_ = false;
  long back_off_cycles_ = 0, back_off_max_cycles_ = 0;
  Eigen::Vector2d back_off_target_ = Eigen::Vector2d::Zero(), back_off_displacement_ = Eigen::Vector2d::Zero();
  double back_off_speed_ = 0;
  std::optional<CollisionDetector> detector_;
  std::optional<BaseCollisionDetector> base_detector_;  // with detection on a robot with a base
  Eigen::VectorXd cqd_, bias_;  // the observer's C qd (from the feed-forward's pass) and b = C qd + g
  bool have_cqd_ = false;
  bool base_brake_ = false;  // observer.detection
  bool expected_interaction_ = false;
  Eigen::VectorXd tau_applied_;      // the last cycle's output: what acts until this one
  Eigen::VectorXd tau_measured_;     // setMeasuredTorque, for the next observer update
  bool have_measured_ = false;
  Eigen::VectorXd qd_n_;             // null-space velocity (nullspaceVelocity), nv buffer
  long cycle_ = 0;
  bool have_prev_ = false, have_valid_ = false, posture_from_state_ = false;
};

}  // namespace omniwbc
