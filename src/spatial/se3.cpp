#include "omniwbc/spatial/se3.hpp"

#include <cmath>

namespace omniwbc {

Vec3 rotationToRpy(const Mat3& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll). Roll is solved from the yaw actually
  // chosen, so at pitch = +-90 deg (where only roll -+ yaw is defined and the
  // entries the usual atan2(R21, R22) reads are rounding noise) the three
  // angles still give R back exactly.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  const double roll = std::atan2(sy * R(0, 2) - cy * R(1, 2), cy * R(1, 1) - sy * R(0, 1));
  return {roll, pitch, yaw};
}

Eigen::Vector4d rotationToQuaternionWxyz(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {q.w(), q.x(), q.y(), q.z()};
}

Vec3 rotationLog(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

}  // namespace omniwbc
