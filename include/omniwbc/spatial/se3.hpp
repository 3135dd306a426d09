#pragma once
// Rigid transforms and rotation helpers (spatial algebra).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omniwbc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Homogeneous transform ^a_b T (eq. 2.7): maps coordinates in b to coordinates in a.
struct SE3 {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  SE3() = default;
  SE3(const Mat3& rot, const Vec3& trans) : R(rot), p(trans) {}

  static SE3 Identity() { return {}; }
  SE3 operator*(const SE3& o) const { return {R * o.R, R * o.p + p}; }
  Vec3 act(const Vec3& x) const { return R * x + p; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R;
    T.topRightCorner<3, 1>() = p;
    return T;
  }
};

/// S(a) with S(a) b = a x b (thesis notation section 1.4).
inline Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

inline Mat3 rotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

/// URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rpyToRotation(const Vec3& rpy) { return rotZ(rpy.z()) * rotY(rpy.y()) * rotX(rpy.x()); }

/// Inverse of rpyToRotation (pitch in [-pi/2, pi/2]).
Vec3 rotationToRpy(const Mat3& R);

/// Unit quaternion of R with eta >= 0 (eqs. 2.12-2.13), returned as (w, x, y, z).
Eigen::Vector4d rotationToQuaternionWxyz(const Mat3& R);

/// Rotation vector (axis * angle) of R, angle in [0, pi].
Vec3 rotationLog(const Mat3& R);

}  // namespace omniwbc
