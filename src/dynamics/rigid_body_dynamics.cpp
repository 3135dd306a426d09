// CRBA, RNEA, gravity, bias, forward dynamics and the all-terms pass (section 2.3).
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"

#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "small_cholesky.hpp"
#include "omniwbc/dynamics/spatial_kinematics.hpp"

namespace omniwbc {

Status crba(const Model& model, Data& data, const VecRef& q) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::crbaPasses(model, data);
  return Status::Ok;
}

Status rnea(const Model& model, Data& data, const VecRef& q, const VecRef& qd, const VecRef& qdd) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  if (const Status s = checkState(model, qdd); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  detail::rneaPasses(model, data, &qd, &qdd, true, data.tau);
  return Status::Ok;
}

Status nonLinearEffects(const Model& model, Data& data, const VecRef& q, const VecRef& qd) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  detail::rneaPasses(model, data, &qd, nullptr, true, data.bias);
  return Status::Ok;
}

Status gravityTorques(const Model& model, Data& data, const VecRef& q) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::rneaPasses(model, data, nullptr, nullptr, true, data.gravity);
  return Status::Ok;
}

Status forwardDynamics(const Model& model, Data& data, const VecRef& q, const VecRef& qd, const VecRef& tau,
                       const VecRef& tau_ext) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  if (const Status s = checkState(model, tau); s != Status::Ok) return s;
  if (const Status s = checkState(model, tau_ext); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  detail::crbaPasses(model, data);
  detail::rneaPasses(model, data, &qd, nullptr, true, data.bias);
  data.qdd = tau + tau_ext - data.bias;
  const bool factored = detail::withSmallSize(model.nv, [&]<int N>() {
    Eigen::Map<Eigen::Matrix<double, N, N>> L(data.M_factor.data(), model.nv, model.nv);
    L = data.M;
    if (!detail::choleskyInPlace<N>(L, model.nv, data.M_inv_diag.data())) return false;
    detail::choleskySolveInPlace<N>(L, data.M_inv_diag.data(), data.qdd.data(), model.nv);
    return true;
  });
  if (!factored) {
    data.qdd.setZero();
    return Status::Singular;
  }
  if (!data.qdd.allFinite()) {
    data.qdd.setZero();
    return Status::Singular;
  }
  return Status::Ok;
}

Status wrenchTorques(const Model& model, Data& data, int body, const Vec3& point, const Vec6& wrench,
                     Eigen::Ref<Eigen::VectorXd> tau_ext) noexcept {
  if (tau_ext.size() != model.nv) return Status::InvalidSize;
  if (!wrench.allFinite()) return Status::NonFinite;
  if (const Status s = pointJacobian(model, data, body, point, data.J); s != Status::Ok) return s;
  tau_ext.noalias() = data.J.transpose() * wrench;  // eq. 2.52
  return Status::Ok;
}

Status computeAllTerms(const Model& model, Data& data, const VecRef& q, const VecRef& qd, int frame,
                       bool with_bias) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  if (const Status s = frameJacobian(model, data, frame, data.J); s != Status::Ok) return s;
  const Frame& fr = model.frames[frame];
  data.oMf[frame] = data.oMi[fr.body] * fr.placement;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  detail::crbaPasses(model, data);
  Vec6 a_g = Vec6::Zero();
  a_g.head<3>() = -model.gravity;
  if (with_bias) {
    detail::rneaPasses(model, data, &qd, nullptr, true, data.bias);
  } else {  // only the accelerations at qdd = 0, for J-dot qd below
    for (int i = 0; i < model.nv; ++i) {
      const int p = model.parent[i];
      data.a[i] = (p >= 0 ? data.a[p] : a_g) + data.Sdot[i] * qd[i];
    }
  }
  // g from the composite inertias: with qd = qdd = 0 every body accelerates at
  // a_g = [-g; 0], so g_i = S_i . (Ic_i a_g).
  // With a_g = [a; 0]: Ic a_g = [m a; h x a].
  const Vec3 ag = a_g.head<3>();
  for (int i = 0; i < model.nv; ++i) {
    const SpatialInertia& Ic = data.Ic[i];
    data.gravity[i] = data.S[i].head<3>().dot(Ic.m * ag) + data.S[i].tail<3>().dot(Ic.h.cross(ag));
  }
  // J-dot qd of the frame origin from the spatial acceleration at qdd = 0:
  // a_p = alpha_lin + alpha_ang x r + w x v_p, r = p - ref.
  const Vec6 alpha = data.a[fr.body] - a_g;
  const Vec6& v = data.v[fr.body];
  const Vec3 r = data.oMf[frame].p - data.ref;
  const Vec3 w = v.tail<3>();
  const Vec3 vp = v.head<3>() + w.cross(r);
  data.jdot_qd.head<3>() = alpha.head<3>() + alpha.tail<3>().cross(r) + w.cross(vp);
  data.jdot_qd.tail<3>() = alpha.tail<3>();
  return Status::Ok;
}

double kineticEnergy(const Model& model, const Data& data) noexcept {
  double T = 0;
  for (int i = 0; i < model.nv; ++i) {
    const Inertia& in = model.body_inertia[i];
    const Vec3 r = data.oMi[i].R * in.com;
    const Vec3 v_com = data.vel[i] + data.omega[i].cross(r);
    const Vec3 w_local = data.oMi[i].R.transpose() * data.omega[i];
    T += 0.5 * in.mass * v_com.squaredNorm() + 0.5 * w_local.dot(in.I_com * w_local);
  }
  return T;
}

}  // namespace omniwbc
