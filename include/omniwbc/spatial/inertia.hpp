#pragma once
// Rigid-body inertial parameters: mass, centre of mass and inertia about the COM.
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

struct Inertia {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();        ///< centre of mass, in the body frame
  Mat3 I_com = Mat3::Zero();      ///< inertia about the COM, axes of the body frame

  /// The same inertia expressed in a frame P, given ^P_B T (this body frame B in P).
  Inertia expressedIn(const SE3& P_T_B) const {
    return {mass, P_T_B.act(com), P_T_B.R * I_com * P_T_B.R.transpose()};
  }

  /// Inertia about the frame origin (parallel-axis theorem).
  Mat3 aboutOrigin() const { return I_com + mass * (com.squaredNorm() * Mat3::Identity() - com * com.transpose()); }

  /// Sum of two inertias expressed in the same frame.
  Inertia operator+(const Inertia& o) const {
    const double m = mass + o.mass;
    if (m <= 0.0) return {};
    const Vec3 c = (mass * com + o.mass * o.com) / m;
    auto shift = [&](const Inertia& b) {
      const Vec3 d = b.com - c;
      return Mat3(b.I_com + b.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
    };
    return {m, c, shift(*this) + shift(o)};
  }
};

}  // namespace omniwbc
