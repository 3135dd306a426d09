#pragma once
// Switching the controlled bodies (base | arm | whole, section 3.3) at run time
// without a jump in the commands. One Controller per mode is built up front
// (allocation-free afterwards). At a switch the incoming controller is reset
// from the measured state; the outgoing one keeps running on its last set point,
// held, for blend_time, and every command (arm torques, base twist and rates,
// wheel speeds) is the smoothstep blend (1 - a) out_old + a out_new,
// a = 3 t^2 - 2 t^3 of t = elapsed / blend_time. Each controller's own torque
// and torque-rate limits still apply; the blend adds at most 1.5 / blend_time
// times the difference of the two commands to their rate.
//
// The set point is the caller's: after a switch it is a pose of the new mode's
// task frame (frame()), e.g. the pose that frame has now (a hold).
#include <string>

#include "omniwbc/control/controller.hpp"

namespace omniwbc {

class ModeSwitchingController {
 public:
  /// Throws omniwbc::Error for a configuration that does not fit the model or a
  /// blend time that is not positive. config.mode is the starting mode; for
  /// Base the task frame is V (config.frame is used for Arm and Whole).
  ModeSwitchingController(ModelPtr model, ControllerConfig config, double blend_time = 0.5);

  /// Starts a switch to `mode` from the measured state (nv each); before the
  /// first update() it is the start mode, without a blend. The same mode:
  /// Ok, nothing changes. A wrong size or a NaN: InvalidSize / NonFinite. A
  /// switch still blending: NotAvailable (request again when blending() is false).
  Status requestMode(Bodies mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  /// One cycle of the active mode's controller on `desired` (a pose of frame()),
  /// blended with the outgoing one while a switch runs. The status is the active
  /// controller's; a failing outgoing controller ends the blend at once.
  Status update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                const DesiredPose& desired, const Vec6* wrench_ext = nullptr) noexcept;
  /// The safe output of the active controller (the blend ends).
  void holdSafe(const char* reason) noexcept;
  /// The damped hold of a fresh arm state (Controller::holdSafe(reason, q, qd)).
  void holdSafe(const char* reason, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
  /// To every mode's controller; a refusal leaves all unchanged.
  Status setStiffness(const Mat6& K) noexcept;
  Status setPosture(const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
  Status setDampingRatio(const Vec6& xi) noexcept;
  Status setPostureGains(const Eigen::Ref<const Eigen::VectorXd>& kp, const Eigen::Ref<const Eigen::VectorXd>& kd) noexcept;
  /// After the contact (Controller's, to every mode's controller): the measured
  /// joint torques for the observers, a declared interaction, forgetting a
  /// latched collision, the stop reaction's base brake.
  void setMeasuredTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept;
  void setExpectedInteraction(bool expected) noexcept;
  void clearCollision() noexcept;
  void setBaseBrake(bool on) noexcept;
  void backOffBase(const Eigen::Vector2d& displacement, double speed) noexcept;

  const ControllerOutput& output() const noexcept { return out_; }
  Bodies mode() const noexcept { return mode_; }
  bool blending() const noexcept { return from_ >= 0; }
  /// 0 at the switch, 1 when the blend is over.
  double blendWeight() const noexcept;
  double blendTime() const noexcept { return blend_time_; }
  /// The task frame of the active mode.
  int frame() const noexcept { return active().config().frame; }
  const Controller& active() const noexcept { return controller(mode_); }
  const Controller& controller(Bodies mode) const noexcept { return *ctl_[index(mode)]; }
  /// Why a mode has no controller (the configuration's error), "" if it has one.
  const std::string& unavailableReason(Bodies mode) const noexcept { return unavailable_[index(mode)]; }

 private:
  static int index(Bodies mode) noexcept { return static_cast<int>(mode); }
  Controller& at(Bodies mode) noexcept { return *ctl_[index(mode)]; }
  void blendOutputs(const ControllerOutput& old, const ControllerOutput& now, double a) noexcept;

  std::unique_ptr<Controller> ctl_[3];
  std::string unavailable_[3];
  Bodies mode_;
  int from_ = -1;              // the outgoing mode's index while blending
  bool ran_ = false;           // update() has run: there are commands to blend from
  DesiredPose held_;           // the outgoing controller's set point, held
  DesiredPose last_desired_;   // the active controller's last set point
  long elapsed_ = 0, blend_cycles_ = 1;
  double blend_time_;
  ControllerOutput out_;
};

}  // namespace omniwbc
