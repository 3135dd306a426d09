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

  Vec6 operator*(const Vec6& v) const {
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
    // R I R^T (symmetric: 6 distinct entries), then the parallel-axis shift m (|c|^2 1 - c c^T).
    const Mat3& R = oMi.R;
    const Mat3& J = in.I_com;
    Mat3 RI;
    RI.noalias() = R * J;
    const double xx = RI.row(0).dot(R.row(0)), yy = RI.row(1).dot(R.row(1)), zz = RI.row(2).dot(R.row(2));
    const double xy = RI.row(0).dot(R.row(1)), xz = RI.row(0).dot(R.row(2)), yz = RI.row(1).dot(R.row(2));
    const double m = in.mass;
    const Vec3 mc = m * c;
    const double mxx = mc.x() * c.x(), myy = mc.y() * c.y(), mzz = mc.z() * c.z();
    const double mxy = mc.x() * c.y(), mxz = mc.x() * c.z(), myz = mc.y() * c.z();
    s.I << xx + myy + mzz, xy - mxy, xz - mxz, xy - mxy, yy + mxx + mzz, yz - myz, xz - mxz, yz - myz,
        zz + mxx + myy;
    return s;
  }
};

}  // namespace omniwbc
