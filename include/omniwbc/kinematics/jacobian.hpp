#pragma once
// Whole-body geometric Jacobians (eqs. 2.23, 2.35, 2.41-2.42) and J-dot q-dot.
// Rows: linear velocity of the point, then angular velocity. Call
// forwardKinematics first (with q-dot for the J-dot functions).
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

/// Which axes the result is expressed in.
enum class Expressed { InS, InLocal };

/// Jacobian of a point fixed on a body (point in the body frame), in S. J is 6 x nv.
Status pointJacobian(const Model& model, const Data& data, int body, const Vec3& point,
                     Eigen::Ref<Matrix6X> J) noexcept;

/// Jacobian of a named frame's origin; InLocal rotates both rows into the frame's axes.
Status frameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J,
                     Expressed expressed = Expressed::InS) noexcept;

/// Re-expresses a 6-row Jacobian (or J-dot) given in S in the axes of any frame F:
/// both row blocks are multiplied by R_SF^T (e.g. R_SF = data.oMf[frame].R, or a desired frame D).
void expressInFrame(const Mat3& R_SF, Eigen::Ref<Matrix6X> J) noexcept;

/// J-dot(q, q-dot) of a point fixed on a body, in S (needs velocities). Jd is 6 x nv.
Status pointJacobianDerivative(const Model& model, const Data& data, int body, const Vec3& point,
                               Eigen::Ref<Matrix6X> Jd) noexcept;

/// J-dot q-dot of a point: its classical acceleration at zero joint acceleration, in S.
Status pointJdotQd(const Model& model, const Data& data, int body, const Vec3& point,
                   const Eigen::Ref<const Eigen::VectorXd>& qd, Vec6& out) noexcept;

/// J-dot q-dot of a named frame's origin, in S or rotated into the frame.
Status frameJdotQd(const Model& model, const Data& data, int frame, const Eigen::Ref<const Eigen::VectorXd>& qd,
                   Vec6& out, Expressed expressed = Expressed::InS) noexcept;

/// Base-only Jacobian of the vehicle twist (eq. 2.35), 6 x 3, constant.
Eigen::Matrix<double, 6, 3> vehicleJacobian() noexcept;

/// Arm-only Jacobian (eq. 2.23) of a frame: the arm columns expressed in the arm base A.
/// Ja is 6 x (nv - 3). Needs model.arm_base_frame.
Status armJacobian(const Model& model, Data& data, int frame, Eigen::Ref<Matrix6X> Ja) noexcept;

}  // namespace omniwbc
