#include "omniwbc/kinematics/forward_kinematics.hpp"

namespace omniwbc {

Status checkState(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  if (x.size() != model.nv) return Status::InvalidSize;
  if (!x.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

namespace {
SE3 jointMotion(JointType type, const Vec3& axis, double q) {
  if (type == JointType::Revolute) return {Eigen::AngleAxisd(q, axis).toRotationMatrix(), Vec3::Zero()};
  return {Mat3::Identity(), axis * q};
}
}  // namespace

Status forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (const Status s = checkState(model, q); s != Status::Ok) return s;
  for (int i = 0; i < model.nv; ++i) {
    const SE3 local = model.joint_placement[i] * jointMotion(model.joint_type[i], model.joint_axis[i], q[i]);
    const int p = model.parent[i];
    data.oMi[i] = p < 0 ? local : data.oMi[p] * local;
    data.axis[i] = data.oMi[i].R * model.joint_axis[i];
  }
  for (std::size_t f = 0; f < model.frames.size(); ++f)
    data.oMf[f] = data.oMi[model.frames[f].body] * model.frames[f].placement;
  return Status::Ok;
}

Status forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  if (const Status s = forwardKinematics(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  // Velocity propagation (eqs. 2.39-2.40 generalised to a tree).
  for (int i = 0; i < model.nv; ++i) {
    const int p = model.parent[i];
    const Vec3 w_p = p < 0 ? Vec3::Zero() : data.omega[p];
    const Vec3 v_p = p < 0 ? Vec3::Zero() : data.vel[p];
    const Vec3 r = p < 0 ? data.oMi[i].p : Vec3(data.oMi[i].p - data.oMi[p].p);
    data.vel[i] = v_p + w_p.cross(r);
    data.omega[i] = w_p;
    if (model.joint_type[i] == JointType::Revolute)
      data.omega[i] += data.axis[i] * qd[i];
    else
      data.vel[i] += data.axis[i] * qd[i];
  }
  return Status::Ok;
}

}  // namespace omniwbc
