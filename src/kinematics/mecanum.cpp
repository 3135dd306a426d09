#include "omniwbc/kinematics/mecanum.hpp"

#include <cmath>

namespace omniwbc {

Status wheelSpeedsFromBodyTwist(const Model& model, const Eigen::Vector3d& twist_V,
                                Eigen::Ref<Eigen::VectorXd> wheel_speeds) noexcept {
  if (model.wheels.empty()) return Status::NotAvailable;
  if (wheel_speeds.size() != static_cast<Eigen::Index>(model.wheels.size())) return Status::InvalidSize;
  if (!twist_V.allFinite()) return Status::NonFinite;
  wheel_speeds.noalias() = model.wheel_matrix * twist_V;
  return Status::Ok;
}

Status wheelSpeedsFromBaseRates(const Model& model, double phi, const Eigen::Vector3d& qd_v,
                                Eigen::Ref<Eigen::VectorXd> wheel_speeds) noexcept {
  if (!std::isfinite(phi)) return Status::NonFinite;
  return wheelSpeedsFromBodyTwist(model, bodyTwistFromBaseRates(phi, qd_v), wheel_speeds);
}

Status bodyTwistFromWheelSpeeds(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& wheel_speeds,
                                Eigen::Vector3d& twist_V) noexcept {
  if (model.wheels.empty()) return Status::NotAvailable;
  if (wheel_speeds.size() != static_cast<Eigen::Index>(model.wheels.size())) return Status::InvalidSize;
  if (!wheel_speeds.allFinite()) return Status::NonFinite;
  twist_V.noalias() = model.wheel_matrix_pinv * wheel_speeds;
  return Status::Ok;
}

Status wheelMatrixAt(const Model& model, double phi, Eigen::Ref<Eigen::MatrixXd> H) noexcept {
  if (model.wheels.empty()) return Status::NotAvailable;
  if (H.rows() != static_cast<Eigen::Index>(model.wheels.size()) || H.cols() != 3) return Status::InvalidSize;
  if (!std::isfinite(phi)) return Status::NonFinite;
  const double c = std::cos(phi), s = std::sin(phi);
  Eigen::Matrix3d Rt;  // R(phi)^T: base rates in S -> body twist in V
  Rt << c, s, 0, -s, c, 0, 0, 0, 1;
  H.noalias() = model.wheel_matrix * Rt;
  return Status::Ok;
}

Status wheelConstraintMatrix(const Model& m, double phi, Eigen::Ref<Eigen::MatrixXd> T) noexcept {
  const int nw = static_cast<int>(m.wheels.size());
  if (m.n_base != Model::kBaseDofs + nw || nw == 0) return Status::NotAvailable;
  if (T.rows() != m.nv || T.cols() != m.nv - nw) return Status::InvalidSize;
  T.setZero();
  if (const Status s = wheelMatrixAt(m, phi, T.block(3, 0, nw, 3)); s != Status::Ok) return s;
  T.topLeftCorner<3, 3>().setIdentity();
  const int na = m.nv - m.n_base;
  T.bottomRightCorner(na, na).setIdentity();
  return Status::Ok;
}

Eigen::Vector3d baseRatesFromBodyTwist(double phi, const Eigen::Vector3d& twist_V) noexcept {
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * twist_V.x() - s * twist_V.y(), s * twist_V.x() + c * twist_V.y(), twist_V.z()};
}

Eigen::Vector3d bodyTwistFromBaseRates(double phi, const Eigen::Vector3d& qd_v) noexcept {
  // R(phi)^T [x-dot, y-dot], phi-dot (the rotation factor of eq. 2.27).
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * qd_v.x() + s * qd_v.y(), -s * qd_v.x() + c * qd_v.y(), qd_v.z()};
}

}  // namespace omniwbc
