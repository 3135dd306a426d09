#include "omniwbc/model/model_builder.hpp"

#include <cmath>
#include <set>

#include <Eigen/SVD>

#include "omniwbc/core/error.hpp"

namespace omniwbc {

ModelBuilder::ModelBuilder(std::string robot_name, std::string source) {
  model_.name = std::move(robot_name);
  model_.source = std::move(source);
}

void ModelBuilder::addPlanarBase(double base_height, const std::string& chassis_name) {
  const JointLimits free;
  addJoint("base_x", "base_x_carrier", -1, SE3(Mat3::Identity(), Vec3(0, 0, base_height)),
           JointType::Prismatic, Vec3::UnitX(), free);
  addJoint("base_y", "base_y_carrier", 0, SE3::Identity(), JointType::Prismatic, Vec3::UnitY(), free);
  addJoint("base_yaw", chassis_name, 1, SE3::Identity(), JointType::Revolute, Vec3::UnitZ(), free);
  addFrame(chassis_name, Model::kChassisBody, SE3::Identity());
}

int ModelBuilder::addJoint(const std::string& joint_name, const std::string& body_name, int parent_body,
                           const SE3& placement, JointType type, const Vec3& axis, const JointLimits& limits) {
  const std::string where = model_.source + ": joint '" + joint_name + "'";
  if (parent_body < -1 || parent_body >= model_.nv) throw Error(where, "parent body index out of range");
  if (!(axis.allFinite() && axis.norm() > 1e-12)) throw Error(where, "joint axis must be a non-zero finite vector");
  if (!(placement.R.allFinite() && placement.p.allFinite())) throw Error(where, "joint origin is not finite");
  model_.joint_names.push_back(joint_name);
  model_.body_names.push_back(body_name);
  model_.parent.push_back(parent_body);
  model_.joint_placement.push_back(placement);
  model_.joint_type.push_back(type);
  model_.joint_axis.push_back(axis.normalized());
  model_.body_inertia.emplace_back();
  model_.limits.push_back(limits);
  return model_.nv++;
}

void ModelBuilder::addInertia(int body, const Inertia& inertia) {
  model_.body_inertia.at(static_cast<std::size_t>(body)) = model_.body_inertia[body] + inertia;
}

int ModelBuilder::addFrame(const std::string& name, int body, const SE3& placement) {
  if (body < 0 || body >= model_.nv) throw Error(model_.source + ": frame '" + name + "'", "unknown body");
  model_.frames.push_back({name, body, placement});
  return static_cast<int>(model_.frames.size()) - 1;
}

void ModelBuilder::addWheel(const MecanumWheel& wheel) { model_.wheels.push_back(wheel); }

void ModelBuilder::setBaseLimits(int base_dof, const JointLimits& limits) {
  model_.limits.at(static_cast<std::size_t>(base_dof)) = limits;
}

void ModelBuilder::setSpecialFrames(const std::string& arm_base, const std::string& flange, const std::string& tool) {
  arm_base_ = arm_base;
  flange_ = flange;
  tool_ = tool;
}

namespace {
/// The first three joints must be prismatic x, prismatic y, revolute z about the
/// world axes (q_v of eq. 2.37), chained, with every other body above the chassis.
void checkPlanarBase(Model& m) {
  const std::string where = m.source + ": base";
  if (m.nv < Model::kBaseDofs + 1) throw Error(where, "a mobile manipulator needs the 3 base joints and at least one arm joint");
  const JointType types[3] = {JointType::Prismatic, JointType::Prismatic, JointType::Revolute};
  const char* names[3] = {"prismatic along world x", "prismatic along world y", "revolute about world z"};
  const Vec3 axes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  SE3 X;  // world placement at q = 0
  for (int i = 0; i < 3; ++i) {
    X = X * m.joint_placement[i];
    const Vec3 a = X.R * m.joint_axis[i];
    if (m.parent[i] != i - 1 || m.joint_type[i] != types[i] || (a - axes[i]).norm() > 1e-9)
      throw Error(where + " joint '" + m.joint_names[i] + "'",
                  std::string("movable joint ") + std::to_string(i + 1) + " must be " + names[i]);
  }
  for (int i = 3; i < m.nv; ++i)
    if (m.parent[i] < Model::kChassisBody)
      throw Error(m.source + ": joint '" + m.joint_names[i] + "'",
                  "every joint after the base must be mounted on the chassis or above it");
  m.base_height = X.p.z();
}
/// A name is text: no control characters (they cannot be written into URDF or
/// MJCF, whose XML 1.0 forbids most of them and folds the rest into spaces).
void checkName(const std::string& src, const char* what, const std::string& name) {
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw Error(src + ": " + what + " name", "contains a control character (code " + std::to_string(u) + ")");
  }
}

}  // namespace

Model ModelBuilder::build() {
  Model m = model_;
  const std::string& src = m.source;
  checkName(src, "robot", m.name);
  for (const auto& n : m.body_names) checkName(src, "body", n);
  for (const auto& n : m.joint_names) checkName(src, "joint", n);
  for (const auto& f : m.frames) checkName(src, "frame", f.name);
  for (const auto& w : m.wheels) checkName(src, "wheel", w.name);
  std::set<std::string> names;
  for (const auto& n : m.joint_names)
    if (!names.insert("joint:" + n).second) throw Error(src + ": joint '" + n + "'", "duplicate joint name");
  for (const auto& f : m.frames)
    if (!names.insert("frame:" + f.name).second) throw Error(src + ": frame '" + f.name + "'", "duplicate frame name");
  for (int i = 0; i < m.nv; ++i) {
    const auto& L = m.limits[i];
    if (L.q_min > L.q_max)
      throw Error(src + ": joint '" + m.joint_names[i] + "'", "q_min > q_max (" + std::to_string(L.q_min) + " > " +
                                                                 std::to_string(L.q_max) + ")");
  }
  checkPlanarBase(m);
  // Topological order: Model::support walks the parents (nothing stored per body).
  for (int i = 0; i < m.nv; ++i)
    if (m.parent[i] >= i) throw Error(src, "bodies are not in topological order");
  auto find = [&](const std::string& n, const char* what) {
    if (n.empty()) return -1;
    const int id = m.frameId(n);
    if (id < 0) throw Error(src, std::string(what) + " frame '" + n + "' is not defined");
    return id;
  };
  for (std::size_t f = 0; f < m.frames.size() && m.vehicle_frame < 0; ++f)
    if (m.frames[f].body == Model::kChassisBody && m.frames[f].placement.R.isIdentity(0.0) &&
        m.frames[f].placement.p.isZero(0.0))
      m.vehicle_frame = static_cast<int>(f);
  if (m.vehicle_frame < 0) {
    m.frames.push_back({m.body_names[Model::kChassisBody], Model::kChassisBody, SE3::Identity()});
    m.vehicle_frame = static_cast<int>(m.frames.size()) - 1;
  }
  m.arm_base_frame = find(arm_base_, "arm base");
  m.flange_frame = find(flange_, "flange");
  m.tool_frame = find(tool_, "tool");
  if (m.tool_frame < 0) m.tool_frame = m.flange_frame >= 0 ? m.flange_frame : static_cast<int>(m.frames.size()) - 1;

  // Wheels: eq. 2.28 at phi = 0, omega_i = (1/r_i) [1, tan g_i] [1 0 -y_i; 0 1 x_i] V_v.
  const int nw = static_cast<int>(m.wheels.size());
  m.wheel_matrix.resize(nw, 3);
  for (int i = 0; i < nw; ++i) {
    const auto& w = m.wheels[i];
    const std::string where = src + ": wheel '" + w.name + "'";
    if (!(w.radius > 0)) throw Error(where, "radius must be > 0");
    if (!(std::abs(std::cos(w.roller_angle)) > 1e-6)) throw Error(where, "roller angle of +-90 deg gives no traction");
    const double t = std::tan(w.roller_angle);
    m.wheel_matrix.row(i) << 1.0 / w.radius, t / w.radius, (w.position.x() * t - w.position.y()) / w.radius;
    // The wheels are rigidly lumped into the chassis in the 3-dof base model (section 3.1.2).
    Inertia wi = w.inertia;
    if (wi.mass > 0) m.body_inertia[Model::kChassisBody] = m.body_inertia[Model::kChassisBody] +
                                                            wi.expressedIn(SE3(Mat3::Identity(), w.position));
  }
  if (nw > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(m.wheel_matrix, Eigen::ComputeThinU | Eigen::ComputeThinV);
    if (nw < 3 || svd.singularValues()(2) < 1e-9 * svd.singularValues()(0))
      throw Error(src + ": base.wheels", "the wheel layout cannot realise every planar twist (H(0) has rank < 3)");
    m.wheel_matrix_pinv = (m.wheel_matrix.transpose() * m.wheel_matrix).inverse() * m.wheel_matrix.transpose();
  } else {
    m.wheel_matrix_pinv.resize(3, 0);
  }
  return m;
}

}  // namespace omniwbc
