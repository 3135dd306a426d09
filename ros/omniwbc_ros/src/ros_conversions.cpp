#include "ros_conversions.hpp"

#include "omniwbc/io/robot_loader.hpp"

#include <cmath>
#include <cstdlib>

#include <ros/console.h>
#include <ros/param.h>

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

geometry_msgs::Point toPoint(const Vec3& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

geometry_msgs::Vector3 toVector3(const Vec3& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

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

RobotStateInput::RobotStateInput(const Model& model, std::string node_name)
    : n_base_(model.n_base), node_(std::move(node_name)),
      arm_names_(model.joint_names.begin() + model.n_base, model.joint_names.end()),
      slot_(arm_names_.size(), -1), q_(Eigen::VectorXd::Zero(model.nv)), qd_(Eigen::VectorXd::Zero(model.nv)),
      effort_(Eigen::VectorXd::Zero(model.nv)) {}

bool RobotStateInput::jointStates(const sensor_msgs::JointState& js) {
  js_ok_ = false;
  for (std::size_t j = 0; j < arm_names_.size(); ++j) {
    slot_[j] = -1;
    for (std::size_t k = 0; k < js.name.size(); ++k)
      if (js.name[k] == arm_names_[j]) slot_[j] = static_cast<int>(k);
    const auto k = static_cast<std::size_t>(slot_[j]);
    if (slot_[j] < 0 || k >= js.position.size() || k >= js.velocity.size() || !std::isfinite(js.position[k]) ||
        !std::isfinite(js.velocity[k])) {
      ROS_WARN_THROTTLE(1.0, "%s: /joint_states dropped: joint '%s' without a finite position and velocity",
                        node_.c_str(), arm_names_[j].c_str());
      return false;
    }
  }
  effort_ok_ = true;
  for (std::size_t j = 0; j < arm_names_.size(); ++j) {
    const auto k = static_cast<std::size_t>(slot_[j]);
    q_[n_base_ + static_cast<int>(j)] = js.position[k];
    qd_[n_base_ + static_cast<int>(j)] = js.velocity[k];
    const bool e = k < js.effort.size() && std::isfinite(js.effort[k]);
    effort_[n_base_ + static_cast<int>(j)] = e ? js.effort[k] : 0.0;
    effort_ok_ = effort_ok_ && e;
  }
  last_js_ = ros::WallTime::now();
  have_js_ = js_ok_ = true;
  return true;
}

bool RobotStateInput::odometry(const nav_msgs::Odometry& o) {
  odom_ok_ = false;
  const double phi = yawOf(o.pose.pose.orientation);
  if (!std::isfinite(phi) || !std::isfinite(o.pose.pose.position.x) || !std::isfinite(o.pose.pose.position.y) ||
      !std::isfinite(o.twist.twist.linear.x) || !std::isfinite(o.twist.twist.linear.y) ||
      !std::isfinite(o.twist.twist.angular.z)) {
    ROS_WARN_THROTTLE(1.0, "%s: odom with a non-finite value dropped", node_.c_str());
    return false;
  }
  q_[0] = o.pose.pose.position.x;
  q_[1] = o.pose.pose.position.y;
  // Unwrapped yaw: the nearest to the last one.
  q_[2] = have_odom_ ? q_[2] + std::remainder(phi - q_[2], 2 * M_PI) : phi;
  // The twist is in the child frame V: base rates in S (eq. 2.27).
  const double c = std::cos(phi), s = std::sin(phi), vx = o.twist.twist.linear.x, vy = o.twist.twist.linear.y;
  qd_[0] = c * vx - s * vy;
  qd_[1] = s * vx + c * vy;
  qd_[2] = o.twist.twist.angular.z;
  last_odom_ = ros::WallTime::now();
  have_odom_ = odom_ok_ = true;
  return true;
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

void applyRobotDescriptionParam(const ros::NodeHandle& pnh, Scenario& scenario) {
  std::string name;
  pnh.param<std::string>("robot_description", name, "");
  if (name.empty()) return;
  std::string xml;
  if (!ros::param::get(name, xml) || xml.empty())
    throw Error(name, "no URDF in this parameter (named by ~robot_description)");
  Model m = loadRobotUrdf(xml, name);
  if (scenario.decouple_base) decoupleBase(m);
  const Model& ref = *scenario.model;
  if (m.joint_names != ref.joint_names) {
    std::string why = "has " + std::to_string(m.nv) + " joints, the scenario's robot " + std::to_string(ref.nv);
    for (std::size_t i = 0; m.nv == ref.nv && i < m.joint_names.size(); ++i)
      if (m.joint_names[i] != ref.joint_names[i]) {
        why = "joint " + std::to_string(i) + " is '" + m.joint_names[i] + "', the scenario's robot has '" +
              ref.joint_names[i] + "'";
        break;
      }
    throw Error(name, why + " (the scenario's gains and start state are for " + ref.name + ")");
  }
  // A task frame given by index is the same-named frame of the new model.
  if (int& f = scenario.controller.frame; f >= 0) {
    const std::string& frame = ref.frames[static_cast<std::size_t>(f)].name;
    f = -1;
    for (std::size_t i = 0; i < m.frames.size(); ++i)
      if (m.frames[i].name == frame) f = static_cast<int>(i);
    if (f < 0) throw Error(name, "has no frame '" + frame + "', the scenario's task frame");
  }
  ROS_INFO("robot '%s' from the URDF in %s (%d joints, %zu mecanum wheels)", m.name.c_str(), name.c_str(), m.nv,
           m.wheels.size());
  scenario.model = shareModel(std::move(m));
}

}  // namespace omniwbc::ros_adapter
