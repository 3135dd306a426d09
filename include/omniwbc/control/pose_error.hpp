#pragma once
// Pose error of the Cartesian impedance (section 3.3.1): everything expressed
// in the desired frame D, orientation by the quaternion error.
#include <Eigen/Geometry>

#include "omniwbc/core/status.hpp"
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// A desired pose in S with its twist and acceleration (S axes).
struct DesiredPose {
  Vec3 p = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();      ///< p-dot_D, omega_D
  Vec3 a = Vec3::Zero(), alpha = Vec3::Zero();  ///< p-ddot_D, omega-dot_D
};

struct PoseError {
  Vec6 x = Vec6::Zero();      ///< x-tilde = [^D p_ed; 2 eps_ed] (eq. 3.5)
  Vec6 xd = Vec6::Zero();     ///< x-tilde-dot (eq. 3.6)
  Vec6 v_t = Vec6::Zero();    ///< eq. 3.8
  Vec6 vd_t = Vec6::Zero();   ///< eq. 3.9
  Mat3 R_SD = Mat3::Identity();
  bool flipped = false;       ///< the short way needed eta < 0 flipped (antipodal quaternion)
};

/// Error of the end-effector pose (X_SE, its twist [p-dot; omega] in S) from the
/// desired pose. NonFinite for NaN input, NotUnitQuaternion for a quaternion whose
/// norm is not 1 within 1e-6; the error is then zero.
Status poseError(const SE3& X_SE, const Vec6& twist_E, const DesiredPose& desired, PoseError& out) noexcept;

/// J_x of eq. 3.7: both row blocks of the S-frame Jacobian rotated into D.
void taskJacobianInD(const Mat3& R_SD, const Eigen::Ref<const Matrix6X>& J_S, Eigen::Ref<Matrix6X> J_x) noexcept;

}  // namespace omniwbc
