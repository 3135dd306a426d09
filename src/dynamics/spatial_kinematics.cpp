#include "omniwbc/dynamics/spatial_kinematics.hpp"

namespace omniwbc::detail {

void spatialPositions(const Model& model, Data& data) noexcept {
  data.ref = data.oMi[model.nv > Model::kChassisBody && model.n_base > 0 ? Model::kChassisBody : 0].p;
  for (int i = 0; i < model.nv; ++i) {
    const Vec3& z = data.axis[i];
    if (model.joint_type[i] == JointType::Revolute) {
      data.S[i].head<3>() = (data.oMi[i].p - data.ref).cross(z);  // velocity of the point at ref
      data.S[i].tail<3>() = z;
    } else {
      data.S[i].head<3>() = z;
      data.S[i].tail<3>().setZero();
    }
    data.Iw[i] = SpatialInertia::fromBody(model.body_inertia[i], data.oMi[i], data.ref);
    data.Ic[i] = data.Iw[i];  // the composites start from the bodies (crbaPasses)
  }
}

void spatialVelocities(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  for (int i = 0; i < model.nv; ++i) {
    const int p = model.parent[i];
    data.v[i] = data.S[i] * qd[i];
    if (p >= 0) data.v[i] += data.v[p];
    data.Sdot[i] = crossMotion(data.v[i], data.S[i]);
  }
}

void rneaPasses(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>* qd,
                const Eigen::Ref<const Eigen::VectorXd>* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  Vec6 a_root = Vec6::Zero();
  if (with_gravity) a_root.head<3>() = -model.gravity;  // gravity as a fictitious base acceleration
  for (int i = 0; i < model.nv; ++i) {
    const int p = model.parent[i];
    data.a[i] = p >= 0 ? data.a[p] : a_root;
    if (qd) data.a[i] += data.Sdot[i] * (*qd)[i];  // v_i x S_i qd_i
    if (qdd) data.a[i] += data.S[i] * (*qdd)[i];
    data.f[i] = data.Iw[i] * data.a[i];
    if (qd) data.f[i] += crossForce(data.v[i], data.Iw[i] * data.v[i]);
  }
  for (int i = model.nv - 1; i >= 0; --i) {
    tau[i] = data.S[i].dot(data.f[i]);
    if (model.parent[i] >= 0) data.f[model.parent[i]] += data.f[i];
  }
}

void crbaPasses(const Model& model, Data& data) noexcept {
  // One backward sweep: Ic_i is complete once its children have been added.
  for (int i = model.nv - 1; i >= 0; --i) {
    if (model.parent[i] >= 0) data.Ic[model.parent[i]] += data.Ic[i];
    const Vec6 F = data.Ic[i] * data.S[i];
    data.M(i, i) = data.S[i].dot(F);
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) {
      data.M(j, i) = data.S[j].dot(F);
      data.M(i, j) = data.M(j, i);
    }
  }
}

}  // namespace omniwbc::detail
