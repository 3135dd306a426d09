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
  for (const int j : model.support[body]) {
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

Status pointJacobianDerivative(const Model& model, const Data& data, int body, const Vec3& point,
                               Eigen::Ref<Matrix6X> Jd) noexcept {
  if (!validBody(model, body)) return Status::UnknownIndex;
  if (Jd.cols() != model.nv) return Status::InvalidSize;
  if (!point.allFinite()) return Status::NonFinite;
  Jd.setZero();
  const Vec3 p = data.oMi[body].act(point);
  // Velocity of the point: origin velocity of its body plus omega x r.
  const Vec3 pd = data.vel[body] + data.omega[body].cross(p - data.oMi[body].p);
  for (const int j : model.support[body]) {
    const Vec3& z = data.axis[j];
    const Vec3 zd = data.omega[j].cross(z);  // the axis is fixed in body j
    if (model.joint_type[j] == JointType::Revolute) {
      Jd.block<3, 1>(0, j) = zd.cross(p - data.oMi[j].p) + z.cross(pd - data.vel[j]);
      Jd.block<3, 1>(3, j) = zd;
    } else {
      Jd.block<3, 1>(0, j) = zd;
    }
  }
  return Status::Ok;
}

Status pointJdotQd(const Model& model, const Data& data, int body, const Vec3& point,
                   const Eigen::Ref<const Eigen::VectorXd>& qd, Vec6& out) noexcept {
  if (!validBody(model, body)) return Status::UnknownIndex;
  if (qd.size() != model.nv) return Status::InvalidSize;
  if (!point.allFinite() || !qd.allFinite()) return Status::NonFinite;
  out.setZero();
  const Vec3 p = data.oMi[body].act(point);
  const Vec3 pd = data.vel[body] + data.omega[body].cross(p - data.oMi[body].p);
  for (const int j : model.support[body]) {
    const Vec3& z = data.axis[j];
    const Vec3 zd = data.omega[j].cross(z);
    if (model.joint_type[j] == JointType::Revolute) {
      out.head<3>() += (zd.cross(p - data.oMi[j].p) + z.cross(pd - data.vel[j])) * qd[j];
      out.tail<3>() += zd * qd[j];
    } else {
      out.head<3>() += zd * qd[j];
    }
  }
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
