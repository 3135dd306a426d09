#include "ros_conversions.hpp"

#include <cmath>
#include <cstdlib>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/scenario_loader.hpp"

namespace omniwbc::ros_adapter {

geometry_msgs::Pose toPose(const Vec3& p, const Eigen::Quaterniond& q) {
  geometry_msgs::Pose m;
  m.position.x = p.x();
  m.position.y = p.y();
  m.position.z = p.z();
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  return m;
}

geometry_msgs::Pose toPose(const SE3& X) { return toPose(X.p, Eigen::Quaterniond(X.R)); }

geometry_msgs::Transform toTransform(const Vec3& p, const Eigen::Quaterniond& q) {
  geometry_msgs::Transform t;
  t.translation.x = p.x();
  t.translation.y = p.y();
  t.translation.z = p.z();
  t.rotation.w = q.w();
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  return t;
}

Vec3 toVec3(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }

Eigen::Quaterniond toQuaternion(const geometry_msgs::Quaternion& q) {
  Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  const double n = e.norm();
  if (!(n > 1e-12)) return Eigen::Quaterniond::Identity();
  e.coeffs() /= n;
  return e;
}

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

Scenario loadScenarioParam(const ros::NodeHandle& pnh) {
  std::string path;
  pnh.param<std::string>("scenario", path, "");
  if (path.empty()) {
    const char* src = std::getenv("OMNIWBC_SOURCE_DIR");
    path = std::string(src ? src : ".") + "/scenarios/thesis/whole_body.yaml";
  }
  std::string variant;
  pnh.param<std::string>("variant", variant, "");
  const std::vector<Scenario> all = loadScenarios(path);
  for (const Scenario& s : all)
    if (variant.empty() || s.label() == variant) return s;
  throw Error(path, "no variant '" + variant + "'");
}

}  // namespace omniwbc::ros_adapter
