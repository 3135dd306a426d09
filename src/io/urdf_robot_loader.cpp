// URDF import (liburdfdom). The first three movable joints are the planar base
// (prismatic x, prismatic y, revolute z about the world axes); fixed joints are
// merged into their parent body; every moving link's inertial counts.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <set>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/model/inertia_check.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/model/model_builder.hpp"

namespace omniwbc {

namespace {

/// Collects urdfdom's console messages so they can be reported in the error.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

SE3 toSE3(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return {q.normalized().toRotationMatrix(), Vec3(p.position.x, p.position.y, p.position.z)};
}

struct UrdfBuild {
  const urdf::ModelInterface& urdf;
  ModelBuilder& builder;
  std::string source;
  std::vector<std::pair<std::string, int>> link_depth;  // link name, number of movable ancestors
  std::string arm_base;                                   // parent link of the first arm joint

  std::set<std::string> visited;

  void visit(const urdf::Link& link, int body, const SE3& X, int depth) {
    const std::string where = source + ": link '" + link.name + "'";
    if (!visited.insert(link.name).second) throw Error(where, "kinematic loop: the link is reached twice");
    if (link.inertial && body >= 0) {
      const auto& in = *link.inertial;
      Inertia I;
      I.mass = in.mass;
      const SE3 Xc = X * toSE3(in.origin);
      Mat3 Ic;
      Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      I.com = Xc.p;
      I.I_com = Xc.R * Ic * Xc.R.transpose();
      checkInertia({I.mass, Vec3::Zero(), Ic}, where + " inertial");
      builder.addInertia(body, I);
    }
    if (body >= 0) {
      builder.addFrame(link.name, body, X);
      link_depth.emplace_back(link.name, depth);
    }
    for (const auto& joint : link.child_joints) {
      const auto child = urdf.getLink(joint->child_link_name);
      const SE3 Xj = X * toSE3(joint->parent_to_joint_origin_transform);
      const std::string jwhere = source + ": joint '" + joint->name + "'";
      switch (joint->type) {
        case urdf::Joint::FIXED:
          visit(*child, body, Xj, depth);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          JointLimits L;
          if (joint->limits) {
            if (joint->type != urdf::Joint::CONTINUOUS) {
              L.q_min = joint->limits->lower;
              L.q_max = joint->limits->upper;
            }
            if (joint->limits->velocity > 0) L.qd_max = joint->limits->velocity;
            if (joint->limits->effort > 0) L.tau_max = joint->limits->effort;
          }
          const Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
          const JointType type =
              joint->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
          if (depth == 3) arm_base = arm_base.empty() ? link.name : arm_base;
          const int nb = builder.addJoint(joint->name, child->name, body, Xj, type, axis, L);
          visit(*child, nb, SE3::Identity(), depth + 1);
          break;
        }
        default:
          throw Error(jwhere, "floating and planar joints are not supported (describe the base as prismatic x, "
                              "prismatic y, revolute z)");
      }
    }
  }
};

}  // namespace

Model loadRobotUrdf(const std::string& xml, const std::string& source) {
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.messages += (capture.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) throw Error(source, "invalid URDF: " + (capture.messages.empty() ? "parse failed" : capture.messages));
  const auto root = urdf->getRoot();
  if (!root) throw Error(source, "URDF has no root link");

  ModelBuilder builder(urdf->getName(), source);
  UrdfBuild b{*urdf, builder, source, {}, {}, {}};
  b.visit(*root, -1, SE3::Identity(), 0);
  // Tool frame: the deepest link (most movable ancestors), last in depth-first order on a tie (the end of the fixed chain).
  std::string tool;
  int best = -1;
  for (const auto& [name, depth] : b.link_depth)
    if (depth >= best) best = depth, tool = name;
  builder.setSpecialFrames(b.arm_base, tool, tool);
  return builder.build();
}

}  // namespace omniwbc
