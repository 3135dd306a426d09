#pragma once
// The physics behind omniwbc_sim (docs/ros.md): the library's Engine, built
// as `omniwbc sim --engine` builds it: "builtin" (BuiltinEngine around the
// Plant of the scenario's plant section) or "mujoco" (MujocoEngine: the roller
// model with the scenario's mujoco section), and what the node needs of the
// engine beyond the Engine interface (the applied arm torques, the engine's
// own view of a frame, MuJoCo's warnings). C++17; the MuJoCo parts only when
// the build has omniwbc_mujoco (OMNIWBC_HAS_MUJOCO).
#include <memory>
#include <string>
#include <vector>

#include "omniwbc/sim/engine.hpp"
#include "omniwbc/sim/scenario.hpp"

namespace omniwbc::ros_adapter {

class SimEngine {
 public:
  /// kind "builtin" or "mujoco"; throws omniwbc::Error for another kind, for
  /// "mujoco" in a build without MuJoCo, or when the engine cannot be built.
  SimEngine(const std::string& kind, const Scenario& scenario);
  ~SimEngine();
  SimEngine(const SimEngine&) = delete;
  SimEngine& operator=(const SimEngine&) = delete;

  Engine& engine() noexcept { return *engine_; }
  const Engine& engine() const noexcept { return *engine_; }
  bool isMujoco() const noexcept { return mujoco_; }

  /// The arm torques the actuators applied in the last step, per arm joint
  /// (the Plant's applied torque; MuJoCo's actuator force on each arm joint).
  void appliedArmTorques(std::vector<double>& out) const;

  /// The pose in S of a model frame as the engine itself places it: MuJoCo's
  /// site of the frame (with the chassis' settled height and tilt, which the
  /// omniwbc model lacks). False for the built-in engine (its truth is the
  /// model's kinematics of q()) or when the frame has no site.
  bool enginePose(int frame, SE3& X) const;

  /// MuJoCo warnings raised since the last call: their number and the last
  /// text (0 for the built-in engine).
  long newWarnings(std::string& last);

 private:
  ModelPtr model_;
  std::unique_ptr<Engine> engine_;
  bool mujoco_ = false;
  std::vector<int> arm_dof_;     // MuJoCo dof of each arm joint
  std::vector<int> frame_site_;  // MuJoCo site of each model frame (-1: none)
  long warnings_seen_ = 0;
};

}  // namespace omniwbc::ros_adapter
