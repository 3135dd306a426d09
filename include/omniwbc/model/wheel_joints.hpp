#pragma once
// The dynamics variant with the wheel angles in q_v (eqs. 2.31, 2.49-2.51):
//   q = [x_v, y_v, phi_v, theta_w1..theta_wn, q_a],  n_v = 3 + n_w.
// Each wheel becomes a body on the chassis, revolute about +y of V at its
// centre, carrying its own inertia (removed from the chassis lump).
#include "omniwbc/model/model.hpp"

namespace omniwbc {

/// The model with one revolute joint per mecanum wheel after the base joints.
/// model.n_base becomes 3 + n_w; throws omniwbc::Error if the robot has no wheels.
Model withWheelJoints(const Model& model);

/// The rolling constraint of this model: wheelConstraintMatrix (kinematics/mecanum.hpp).

}  // namespace omniwbc
