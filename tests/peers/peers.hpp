#pragma once
// The peer libraries omniwbc is checked and benchmarked against: KDL (the arm
// chain) and MuJoCo (the whole body, from the exported MJCF).
#include <memory>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <mujoco/mujoco.h>

#include "omniwbc/model/model.hpp"

namespace omniwbc::peers {

/// The arm of a model as a KDL chain rooted at the chassis frame (base held at
/// q_v = 0), or the whole of a fixed-base model. Requires a chain.
KDL::Chain kdlArmChain(const Model& model);

/// A MuJoCo model of the exported MJCF, with its data and the omniwbc-to-MuJoCo
/// coordinate map (by joint name).
class MujocoPeer {
 public:
  explicit MujocoPeer(const Model& model);
  ~MujocoPeer();
  MujocoPeer(const MujocoPeer&) = delete;
  MujocoPeer& operator=(const MujocoPeer&) = delete;

  /// Sets qpos, qvel from omniwbc coordinates.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// mj_fwdPosition + mj_fwdVelocity (M in qM, bias in qfrc_bias).
  void forwardPositionVelocity();
  /// Dense M in omniwbc order (after forwardPositionVelocity).
  Eigen::MatrixXd massMatrix() const;
  /// qfrc_bias = C qd + g in omniwbc order.
  Eigen::VectorXd bias() const;

  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<int> dof_of;  ///< MuJoCo dof of each omniwbc coordinate
  std::vector<mjtNum> dense;
};

}  // namespace omniwbc::peers
