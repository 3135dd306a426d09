#pragma once
// Obstacles of a scenario: bodies the robot can hit (docs/collision.md).
#include <string>

#include "omniwbc/model/point_of_interest.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// A body in the world the robot can hit (MuJoCo only; docs/collision.md).
/// Fixed: a box welded to the world, touched through MuJoCo's own (rigid)
/// contacts. Human: a body region as ISO/TS 15066 Annex A models it (Table
/// A.2, robot-facts.md): a vertical cylinder of the region's effective mass
/// m_H, free to move along `axis` but held at `center` by a soft spring-damper
/// (the person's stance, `stance_hz`), touched through a contact spring of the
/// region's constant k (and a damper): the force on the robot is k delta + c
/// delta-dot for a penetration delta, so a free hit at speed v gives the
/// standard's peak force v sqrt(mu k), mu the reduced mass of robot and region.
struct Obstacle {
  std::string name;
  enum class Kind { Fixed, Human } kind = Kind::Fixed;
  Vec3 center = Vec3::Zero();             ///< S, m: the box's or the cylinder's centre at rest
  Vec3 half_size = Vec3::Constant(0.05);  ///< Fixed: the box's half sizes, m
  double radius = 0.05, half_height = 0.1;  ///< Human: the cylinder, m
  BodyRegion region = BodyRegion::LowerArm;  ///< Human: the region (k, m_H, F_max)
  Vec3 axis = Vec3::UnitX();              ///< Human: the direction it moves along (unit, horizontal)
  double stiffness = 0;                   ///< N/m; Human: the region's k
  double mass = 0;                        ///< kg; Human: the region's m_H
  double damping_ratio = 0.1;             ///< Human: of the contact spring with m_H: c = 2 zeta sqrt(k m_H)
  double stance_hz = 2.0;                 ///< Human: the stance spring's natural frequency (critically damped)
  /// N: the region's transient contact limit, 2 F_max (ISO/TS 15066 5.5.5.4); the report compares the peak with it.
  double transient_limit = 0;
};

}  // namespace omniwbc
