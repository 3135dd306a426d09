#include <sstream>

#include <fmt/format.h>

#include "omniwbc/io/robot_export.hpp"
#include "xml_text.hpp"

namespace omniwbc {

namespace {
std::string v3(const Vec3& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }
std::string origin(const SE3& X) {
  return fmt::format("<origin xyz=\"{}\" rpy=\"{}\"/>", v3(X.p), v3(rotationToRpy(X.R)));
}
double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
using detail::xmlEscape;
}  // namespace

std::string exportUrdf(const Model& m) {
  std::ostringstream out;
  // A is a frame of its own on the chassis (not the chassis link itself).
  const bool a_link = m.arm_base_frame >= 0 && m.n_base > 0 && m.frames[m.arm_base_frame].body == m.parent[m.n_base] &&
                      m.frames[m.arm_base_frame].name != m.body_names[m.frames[m.arm_base_frame].body];
  out << fmt::format("<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n  <link name=\"world\"/>\n", xmlEscape(m.name));
  for (int i = 0; i < m.nv; ++i) {
    const Inertia& in = m.body_inertia[i];
    out << fmt::format("  <link name=\"{}\">", xmlEscape(m.body_names[i]));
    if (in.mass > 0) {
      const Mat3& I = in.I_com;
      out << fmt::format("<inertial><origin xyz=\"{}\" rpy=\"0 0 0\"/><mass value=\"{:.17g}\"/><inertia ixx=\"{:.17g}\" "
                         "ixy=\"{:.17g}\" ixz=\"{:.17g}\" iyy=\"{:.17g}\" iyz=\"{:.17g}\" izz=\"{:.17g}\"/></inertial>",
                         v3(in.com), in.mass, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
    }
    out << "</link>\n";
    const auto& L = m.limits[i];
    const bool revolute = m.joint_type[i] == JointType::Revolute;
    const bool continuous = revolute && !std::isfinite(L.q_min) && !std::isfinite(L.q_max);
    // The first arm joint hangs on the arm base frame A's link (so a reader finds A again).
    const bool on_A = i == m.n_base && m.n_base > 0 && a_link;
    const std::string parent = m.parent[i] < 0 ? "world" : on_A ? m.frames[m.arm_base_frame].name : m.body_names[m.parent[i]];
    const SE3 placement = on_A ? m.frames[m.arm_base_frame].placement.inverse() * m.joint_placement[i] : m.joint_placement[i];
    out << fmt::format("  <joint name=\"{}\" type=\"{}\"><parent link=\"{}\"/><child link=\"{}\"/>{}<axis xyz=\"{}\"/>",
                       xmlEscape(m.joint_names[i]), continuous ? "continuous" : revolute ? "revolute" : "prismatic",
                       xmlEscape(parent), xmlEscape(m.body_names[i]), origin(placement), v3(m.joint_axis[i]));
    out << fmt::format("<limit lower=\"{:.17g}\" upper=\"{:.17g}\" effort=\"{:.17g}\" velocity=\"{:.17g}\"/></joint>\n",
                       finiteOr(L.q_min, -1e9), finiteOr(L.q_max, 1e9), finiteOr(L.tau_max, 0.0),
                       finiteOr(L.qd_max, 0.0));
  }
  for (const auto& f : m.frames) {
    if (f.name == m.body_names[f.body]) continue;  // the body's own link
    out << fmt::format("  <link name=\"{}\"/>\n  <joint name=\"{}_fixed\" type=\"fixed\"><parent link=\"{}\"/>"
                       "<child link=\"{}\"/>{}</joint>\n",
                       xmlEscape(f.name), xmlEscape(f.name), xmlEscape(m.body_names[f.body]), xmlEscape(f.name),
                       origin(f.placement));
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace omniwbc
