#include "omniwbc/kinematics/jacobian.hpp"

namespace omniwbc {

namespace {
bool validBody(const Model& m, int body) { return body >= 0 && body < m.nv; }
bool validFrame(const Model& m, int frame) { return frame >= 0 && frame < static_cast<int>(m.frames.size()); }

void rotateRows(const Mat3& Rt, Eigen::Ref<Matrix6X> J) {
  for (int c = 0; c < J.cols(); ++c) {
    J.block<3, 1>(0, c) = Rt * J.block<3, 1>(0, c);
    J.block<3, 1>(3, c) = Rt * J.block<3, 1>(3, c);
  }
}
}  // namespace

void expressInFrame(const Mat3& R_SF, Eigen::Ref<Matrix6X> J) noexcept { rotateRows(R_SF.transpose(), J); }

Status pointJacobian(const Model& model, const Data& data, int body, const Vec3& point,
                     Eigen::Ref<Matrix6X> J) noexcept {
  if (!validBody(model, body)) return Status::UnknownIndex;
  if (J.cols() != model.nv) return Status::InvalidSize;
  if (!point.allFinite()) return Status::NonFinite;
  J.setZero();
  const Vec3 p = data.oMi[body].act(point);
  for (const int j : model.support(body)) {
    const Vec3& z = data.axis[j];
    if (model.joint_type[j] == JointType::Revolute) {  // eq. 2.23 column
      J.block<3, 1>(0, j) = z.cross(p - data.oMi[j].p);
      J.block<3, 1>(3, j) = z;
    } else {
      J.block<3, 1>(0, j) = z;
    }
  }
  return Status::Ok;
}

Status frameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J,
                     Expressed expressed) noexcept {
  if (!validFrame(model, frame)) return Status::UnknownIndex;
  const Frame& f = model.frames[frame];
  const Status s = pointJacobian(model, data, f.body, f.placement.p, J);
  if (s == Status::Ok && expressed == Expressed::InLocal)
    rotateRows((data.oMi[f.body].R * f.placement.R).transpose(), J);
  return s;
}

namespace {
/// Column j of J-dot for the point p (in S) moving at pd: the derivative of
/// [z_j x (p - p_j); z_j] (revolute) or [z_j; 0] (prismatic), z-dot_j = w_j x z_j.
Vec6 jacobianColumnDerivative(const Model& model, const Data& data, int j, const Vec3& p, const Vec3& pd) {
  const Vec3& z = data.axis[j];
  const Vec3 zd = data.omega[j].cross(z);  // the axis is fixed in body j
  Vec6 col;
  if (model.joint_type[j] == JointType::Revolute) {
    col.head<3>() = zd.cross(p - data.oMi[j].p) + z.cross(pd - data.vel[j]);
    col.tail<3>() = zd;
  } else {
    col.head<3>() = zd;
    col.tail<3>().setZero();
  }
  return col;
}

/// The point in S and its velocity: origin velocity of its body plus omega x r.
void pointAndVelocity(const Data& data, int body, const Vec3& point, Vec3& p, Vec3& pd) {
  p = data.oMi[body].act(point);
  pd = data.vel[body] + data.omega[body].cross(p - data.oMi[body].p);
}
}  // namespace

Status pointJacobianDerivative(const Model& model, const Data& data, int body, const Vec3& point,
                               Eigen::Ref<Matrix6X> Jd) noexcept {
  if (!validBody(model, body)) return Status::UnknownIndex;
  if (Jd.cols() != model.nv) return Status::InvalidSize;
  if (!point.allFinite()) return Status::NonFinite;
  Jd.setZero();
  Vec3 p, pd;
  pointAndVelocity(data, body, point, p, pd);
  for (const int j : model.support(body)) Jd.col(j) = jacobianColumnDerivative(model, data, j, p, pd);
  return Status::Ok;
}

Status pointJdotQd(const Model& model, const Data& data, int body, const Vec3& point,
                   const Eigen::Ref<const Eigen::VectorXd>& qd, Vec6& out) noexcept {
  if (!validBody(model, body)) return Status::UnknownIndex;
  if (qd.size() != model.nv) return Status::InvalidSize;
  if (!point.allFinite() || !qd.allFinite()) return Status::NonFinite;
  out.setZero();
  Vec3 p, pd;
  pointAndVelocity(data, body, point, p, pd);
  for (const int j : model.support(body)) out += jacobianColumnDerivative(model, data, j, p, pd) * qd[j];
  return Status::Ok;
}

Status frameJdotQd(const Model& model, const Data& data, int frame, const Eigen::Ref<const Eigen::VectorXd>& qd,
                   Vec6& out, Expressed expressed) noexcept {
  if (!validFrame(model, frame)) return Status::UnknownIndex;
  const Frame& f = model.frames[frame];
  const Status s = pointJdotQd(model, data, f.body, f.placement.p, qd, out);
  if (s == Status::Ok && expressed == Expressed::InLocal) {
    const Mat3 Rt = (data.oMi[f.body].R * f.placement.R).transpose();
    out.head<3>() = Rt * out.head<3>().eval();
    out.tail<3>() = Rt * out.tail<3>().eval();
  }
  return s;
}

Eigen::Matrix<double, 6, 3> vehicleJacobian() noexcept {
  Eigen::Matrix<double, 6, 3> Jv = Eigen::Matrix<double, 6, 3>::Zero();
  Jv(0, 0) = 1.0;
  Jv(1, 1) = 1.0;
  Jv(5, 2) = 1.0;
  return Jv;
}

Status armJacobian(const Model& model, Data& data, int frame, Eigen::Ref<Matrix6X> Ja) noexcept {
  if (!validFrame(model, frame) || model.arm_base_frame < 0) return Status::UnknownIndex;
  if (Ja.cols() != model.armDofs()) return Status::InvalidSize;
  // Ja = V_a^-1 (arm columns of the whole-body J): rotate into A (eq. 2.41).
  Matrix6X& J = data.J;
  const Status s = frameJacobian(model, data, frame, J);
  if (s != Status::Ok) return s;
  Ja = J.rightCols(model.armDofs());
  const Frame& A = model.frames[model.arm_base_frame];
  rotateRows((data.oMi[A.body].R * A.placement.R).transpose(), Ja);
  return Status::Ok;
}

}  // namespace omniwbc
