#include "omniwbc/kinematics/forward_kinematics.hpp"

#include <cmath>

namespace omniwbc {

Status checkState(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  if (x.size() != model.nv) return Status::InvalidSize;
  if (!x.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

namespace {
/// ^parent_body T = placement * motion(q); axes along z (all DH joints) take a shortcut.
void localPlacement(const SE3& X, JointType type, const Vec3& axis, double q, SE3& out) {
  const bool z = axis.x() == 0.0 && axis.y() == 0.0;
  if (type == JointType::Prismatic) {
    out.R = X.R;
    out.p = X.p + X.R * (axis * q);
    return;
  }
  const double c = std::cos(q), s = std::sin(q);
  if (z) {  // R Rz(q): two columns mixed, the third kept
    out.R.col(0) = c * X.R.col(0) + s * X.R.col(1);
    out.R.col(1) = c * X.R.col(1) - s * X.R.col(0);
    out.R.col(2) = X.R.col(2);
  } else {  // Rodrigues
    const Mat3 Rq = c * Mat3::Identity() + s * skew(axis) + (1.0 - c) * axis * axis.transpose();
    out.R.noalias() = X.R * Rq;
  }
  out.p = X.p;
}
}  // namespace

Status bodyPlacements(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (const Status s = checkState(model, q); s != Status::Ok) return s;
  SE3 local;
  for (int i = 0; i < model.nv; ++i) {
    localPlacement(model.joint_placement[i], model.joint_type[i], model.joint_axis[i], q[i], local);
    const int p = model.parent[i];
    if (p < 0) {
      data.oMi[i] = local;
    } else {
      data.oMi[i].R.noalias() = data.oMi[p].R * local.R;
      data.oMi[i].p.noalias() = data.oMi[p].R * local.p;
      data.oMi[i].p += data.oMi[p].p;
    }
    data.axis[i].noalias() = data.oMi[i].R * model.joint_axis[i];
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
