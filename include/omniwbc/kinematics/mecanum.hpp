#pragma once
// Mecanum wheel kinematics (eqs. 2.25-2.30).
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc {

/// Wheel speeds from the vehicle body twist (v_x, v_y, omega_z) in V (eq. 2.30).
Status wheelSpeedsFromBodyTwist(const Model& model, const Eigen::Vector3d& twist_V,
                                Eigen::Ref<Eigen::VectorXd> wheel_speeds) noexcept;

/// Wheel speeds from the base coordinate rates (x_v-dot, y_v-dot, phi_v-dot) in S (eq. 2.27).
Status wheelSpeedsFromBaseRates(const Model& model, double phi, const Eigen::Vector3d& qd_v,
                                Eigen::Ref<Eigen::VectorXd> wheel_speeds) noexcept;

/// Least-squares body twist in V from measured wheel speeds (pseudo-inverse of H(0)).
Status bodyTwistFromWheelSpeeds(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& wheel_speeds,
                                Eigen::Vector3d& twist_V) noexcept;

/// H(phi) = H(0) R(phi)^T (eq. 2.29): wheel speeds per base coordinate rate. H is n_w x 3.
Status wheelMatrixAt(const Model& model, double phi, Eigen::Ref<Eigen::MatrixXd> H) noexcept;

/// Rolling without slip for the wheel-angle model of withWheelJoints (eqs. 2.49-2.51):
/// the full velocity [qd_v, theta-dot, qd_a] = T(phi) [qd_v, qd_a] with
/// theta-dot = H(phi) qd_v. T is nv x (nv - n_w).
Status wheelConstraintMatrix(const Model& wheel_model, double phi, Eigen::Ref<Eigen::MatrixXd> T) noexcept;

/// Base coordinate rates in S from a body twist in V: rotate by phi.
Eigen::Vector3d baseRatesFromBodyTwist(double phi, const Eigen::Vector3d& twist_V) noexcept;
/// Body twist in V from base coordinate rates in S: rotate by -phi (the inverse).
Eigen::Vector3d bodyTwistFromBaseRates(double phi, const Eigen::Vector3d& qd_v) noexcept;

}  // namespace omniwbc
