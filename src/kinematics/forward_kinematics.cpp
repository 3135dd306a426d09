#include "omniwbc/kinematics/forward_kinematics.hpp"

#include <cmath>

namespace omniwbc {

Status checkState(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  if (x.size() != model.nv) return Status::InvalidSize;
  if (!x.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status bodyPlacements(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (const Status s = checkState(model, q); s != Status::Ok) return s;
  for (int i = 0; i < model.nv; ++i) {
    // ^S_i T = ^S_parent T * placement * motion(q_i)
    const SE3& X = model.joint_placement[i];
    const Vec3& axis = model.joint_axis[i];
    const int p = model.parent[i];
    SE3& out = data.oMi[i];
    if (p < 0) {
      out = X;
    } else {
      out.R.noalias() = data.oMi[p].R * X.R;
      out.p.noalias() = data.oMi[p].R * X.p;
      out.p += data.oMi[p].p;
    }
    const bool z_axis = axis.x() == 0.0 && axis.y() == 0.0 && axis.z() == 1.0;
    if (model.joint_type[i] == JointType::Prismatic) {
      out.p.noalias() += out.R * (axis * q[i]);
    } else {
      const double c = std::cos(q[i]), s = std::sin(q[i]);
      if (z_axis) {  // all DH joints: R Rz(q) mixes two columns
        const Vec3 c0 = out.R.col(0);
        out.R.col(0) = c * c0 + s * out.R.col(1);
        out.R.col(1) = c * out.R.col(1) - s * c0;
      } else {  // Rodrigues
        const Mat3 Rq = c * Mat3::Identity() + s * skew(axis) + (1.0 - c) * axis * axis.transpose();
        out.R = (out.R * Rq).eval();
      }
    }
    if (z_axis)
      data.axis[i] = out.R.col(2);
    else
      data.axis[i].noalias() = out.R * axis;
  }
  return Status::Ok;
}

Status forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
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
