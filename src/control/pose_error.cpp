#include "omniwbc/control/pose_error.hpp"

#include <cmath>

namespace omniwbc {

Status poseError(const SE3& X_SE, const Vec6& twist_E, const DesiredPose& d, PoseError& out) noexcept {
  out = PoseError{};
  if (!X_SE.R.allFinite() || !X_SE.p.allFinite() || !twist_E.allFinite() || !d.p.allFinite() ||
      !d.q.coeffs().allFinite() || !d.v.allFinite() || !d.w.allFinite() || !d.a.allFinite() ||
      !d.alpha.allFinite())
    return Status::NonFinite;
  if (std::abs(d.q.norm() - 1.0) > 1e-6) return Status::NotUnitQuaternion;
  const Mat3 R = d.q.toRotationMatrix();  // ^S_D R
  const Mat3 Rt = R.transpose();
  out.R_SD = R;
  const Vec3 dp = X_SE.p - d.p;
  // eq. 3.5: ^D p_ed and 2 eps_ed with ^D q_ed = q_ds^-1 * q_es (eq. 2.19).
  Eigen::Quaterniond q_es(X_SE.R);
  Eigen::Quaterniond q_ed = d.q.conjugate() * q_es;
  if (q_ed.w() < 0) {  // the short way (section 3.3.1, antipodal quaternions)
    q_ed.coeffs() = -q_ed.coeffs();
    out.flipped = true;
  }
  out.x.head<3>() = Rt * dp;
  out.x.tail<3>() = 2.0 * q_ed.vec();
  // eq. 3.8: v_t = diag(R^T, R^T) [p-dot_D + w_D x (p_E - p_D); w_D]
  const Vec3 a = d.v + d.w.cross(dp);
  out.v_t.head<3>() = Rt * a;
  out.v_t.tail<3>() = Rt * d.w;
  // eq. 3.6 = J_x q-dot - v_t (eq. 3.7)
  out.xd.head<3>() = Rt * twist_E.head<3>() - out.v_t.head<3>();
  out.xd.tail<3>() = Rt * twist_E.tail<3>() - out.v_t.tail<3>();
  // eq. 3.9: d/dt (R^T y) = R^T (y-dot - w_D x y)
  const Vec3 a_dot = d.a + d.alpha.cross(dp) + d.w.cross(twist_E.head<3>() - d.v);
  out.vd_t.head<3>() = Rt * (a_dot - d.w.cross(a));
  out.vd_t.tail<3>() = Rt * d.alpha;
  return Status::Ok;
}

void taskJacobianInD(const Mat3& R_SD, const Eigen::Ref<const Matrix6X>& J_S, Eigen::Ref<Matrix6X> J_x) noexcept {
  const Mat3 Rt = R_SD.transpose();
  J_x.topRows<3>().noalias() = Rt * J_S.topRows<3>();
  J_x.bottomRows<3>().noalias() = Rt * J_S.bottomRows<3>();
}

}  // namespace omniwbc
