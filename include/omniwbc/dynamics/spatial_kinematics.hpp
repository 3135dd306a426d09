#pragma once
// Internal: spatial motion subspaces, velocities and inertias in S axes about
// the instantaneous chassis position (a fixed point, chosen to keep lever arms
// short). Needs forwardKinematics.
#include "omniwbc/model/data.hpp"

namespace omniwbc::detail {

/// data.ref, data.S, data.Iw (and data.Ic = data.Iw) from data.oMi and data.axis.
void spatialPositions(const Model& model, Data& data) noexcept;

/// data.v (body velocities) and data.Sdot = v x S.
void spatialVelocities(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;

/// RNEA passes on spatialPositions (+ spatialVelocities when with_velocity):
/// writes tau = M qdd + C qd + g (qdd may be null for zero, gravity may be off).
void rneaPasses(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>* qd,
                const Eigen::Ref<const Eigen::VectorXd>* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

/// CRBA on spatialPositions -> data.M and the composites data.Ic (once per spatialPositions).
void crbaPasses(const Model& model, Data& data) noexcept;

}  // namespace omniwbc::detail
