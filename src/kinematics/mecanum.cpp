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
  // Body twist = R(phi)^T [x-dot, y-dot], phi-dot (the rotation factor of eq. 2.27).
  const double c = std::cos(phi), s = std::sin(phi);
  const Eigen::Vector3d twist(c * qd_v.x() + s * qd_v.y(), -s * qd_v.x() + c * qd_v.y(), qd_v.z());
  return wheelSpeedsFromBodyTwist(model, twist, wheel_speeds);
}

Status bodyTwistFromWheelSpeeds(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& wheel_speeds,
                                Eigen::Vector3d& twist_V) noexcept {
  if (model.wheels.empty()) return Status::NotAvailable;
  if (wheel_speeds.size() != static_cast<Eigen::Index>(model.wheels.size())) return Status::InvalidSize;
  if (!wheel_speeds.allFinite()) return Status::NonFinite;
  twist_V.noalias() = model.wheel_matrix_pinv * wheel_speeds;
  return Status::Ok;
}

Eigen::Vector3d baseRatesFromBodyTwist(double phi, const Eigen::Vector3d& twist_V) noexcept {
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * twist_V.x() - s * twist_V.y(), s * twist_V.x() + c * twist_V.y(), twist_V.z()};
}

}  // namespace omniwbc
