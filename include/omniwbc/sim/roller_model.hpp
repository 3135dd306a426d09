#pragma once
// The settings of the physics model with mecanum rollers (docs/mujoco.md),
// independent of how it is written out (io/robot_export.hpp writes it as MJCF).
#include <vector>

#include "omniwbc/sim/obstacle.hpp"

namespace omniwbc {

/// The physics model of docs/mujoco.md: a floor, the chassis on a free joint,
/// every mecanum wheel a hub (hinge about y_V) carrying passive rollers whose
/// axes sit at the roller angle, so the base moves only through wheel-floor
/// contact; the arm with capsule collision shapes; wheel velocity servos and
/// arm torque motors; the implicit integrator.
struct RollerModelOptions {
  double timestep = 0.001;
  int rollers_per_wheel = 12;
  double roller_radius_fraction = 0.25;  ///< roller radius / wheel radius
  double roller_mass_fraction = 0.3;     ///< share of the wheel mass in its rollers
  double friction = 1.0;                 ///< roller-floor sliding friction coefficient
  double wheel_time_constant = 0.01;     ///< s: sets the servo gain kv = J_wheel / T
  double wheel_torque_max = 0.0;         ///< N m per wheel, 0 = unlimited
  /// MuJoCo's implicit integrator (default), or semi-implicit Euler (about 3x
  /// faster; stable here because the wheel servos are then joint damping,
  /// which Euler treats implicitly, plus a motor: needs wheel_torque_max = 0).
  enum class Integrator { Implicit, Euler } integrator = Integrator::Implicit;
  double link_radius = 0.05;             ///< m, the arm's capsules
  int image_width = 960, image_height = 540;  ///< offscreen buffer for rendering
  bool joint_limits = true;
  /// Bodies in the world (docs/collision.md): they touch the arm's capsules, the
  /// chassis shell and the wheels, not the floor.
  std::vector<Obstacle> obstacles;
};

}  // namespace omniwbc
