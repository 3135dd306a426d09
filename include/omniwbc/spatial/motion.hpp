#pragma once
// Spatial (6D) vectors in Plücker coordinates, ordered [linear; angular] like
// the Jacobians. Motion m = [v; w] (v: velocity of the body point at the
// reference point), force f = [f; n] (n: moment about the reference point).
#include "omniwbc/spatial/inertia.hpp"

namespace omniwbc {

/// m1 x m2 (motion cross product).
inline Vec6 crossMotion(const Vec6& a, const Vec6& b) {
  Vec6 r;
  r.head<3>() = a.tail<3>().cross(b.head<3>()) + a.head<3>().cross(b.tail<3>());
  r.tail<3>() = a.tail<3>().cross(b.tail<3>());
  return r;
}

/// m x* f (force cross product).
inline Vec6 crossForce(const Vec6& m, const Vec6& f) {
  Vec6 r;
  r.head<3>() = m.tail<3>().cross(f.head<3>());
  r.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return r;
}

/// Matrix of (m x): crossMotion(m, x) = crossMotionMatrix(m) x.
inline Mat6 crossMotionMatrix(const Vec6& m) {
  Mat6 X = Mat6::Zero();
  X.block<3, 3>(0, 0) = skew(m.tail<3>());
  X.block<3, 3>(0, 3) = skew(m.head<3>());
  X.block<3, 3>(3, 3) = skew(m.tail<3>());
  return X;
}

/// Matrix of (m x*) = -(m x)^T.
inline Mat6 crossForceMatrix(const Vec6& m) { return -crossMotionMatrix(m).transpose(); }

/// Matrix of (f x-bar*): (f x-bar*) m = m x* f.
inline Mat6 crossForceBarMatrix(const Vec6& f) {
  Mat6 X = Mat6::Zero();
  X.block<3, 3>(0, 3) = skew(f.head<3>());
  X.block<3, 3>(3, 0) = skew(f.head<3>());
  X.block<3, 3>(3, 3) = skew(f.tail<3>());
  return -X;
}

/// Spatial inertia about a reference point, in S axes, in the additive form
/// (mass, first moment h = m c, rotational inertia about the point).
struct SpatialInertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 I = Mat3::Zero();

  [[gnu::always_inline]] Vec6 operator*(const Vec6& v) const {
    Vec6 f;
    f.head<3>() = m * v.head<3>() - h.cross(v.tail<3>());
    f.tail<3>() = h.cross(v.head<3>()) + I * v.tail<3>();
    return f;
  }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  Mat6 matrix() const {
    Mat6 X;
    X << m * Mat3::Identity(), -skew(h), skew(h), I;
    return X;
  }
  /// From a body inertia (in its body frame), the body's pose and the reference point, all in S.
  static SpatialInertia fromBody(const Inertia& in, const SE3& oMi, const Vec3& ref) {
    SpatialInertia s;
    if (in.mass == 0.0) return s;  // massless carrier bodies
    const Vec3 c = oMi.R * in.com + (oMi.p - ref);
    s.m = in.mass;
    s.h = in.mass * c;
    // R I R^T (symmetric: 6 distinct entries, written out), then the parallel-axis
    // shift m (|c|^2 1 - c c^T).
    const Mat3& R = oMi.R;
    const Mat3& J = in.I_com;
    double T[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) T[r][k] = R(r, 0) * J(0, k) + R(r, 1) * J(1, k) + R(r, 2) * J(2, k);
    auto entry = [&](int a, int b) { return T[a][0] * R(b, 0) + T[a][1] * R(b, 1) + T[a][2] * R(b, 2); };
    const double m = in.mass, cx = c.x(), cy = c.y(), cz = c.z();
    const double mxx = m * cx * cx, myy = m * cy * cy, mzz = m * cz * cz;
    const double mxy = m * cx * cy, mxz = m * cx * cz, myz = m * cy * cz;
    const double xy = entry(0, 1) - mxy, xz = entry(0, 2) - mxz, yz = entry(1, 2) - myz;
    s.I(0, 0) = entry(0, 0) + myy + mzz;
    s.I(1, 1) = entry(1, 1) + mxx + mzz;
    s.I(2, 2) = entry(2, 2) + mxx + myy;
    s.I(0, 1) = s.I(1, 0) = xy;
    s.I(0, 2) = s.I(2, 0) = xz;
    s.I(1, 2) = s.I(2, 1) = yz;
    return s;
  }
};

}  // namespace omniwbc
