#pragma once
// Forward kinematics of every body and named frame in S (eqs. 2.22, 2.32, 2.38).
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

/// Checks size and finiteness of a state vector (nv entries).
Status checkState(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

/// Body placements data.oMi and joint axes data.axis in S (no frames, no velocities):
/// all the dynamics algorithms need.
Status bodyPlacements(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// Body placements data.oMi, frame placements data.oMf and joint axes data.axis in S.
Status forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// As above, plus body angular velocities data.omega and origin velocities data.vel in S.
Status forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;

}  // namespace omniwbc
