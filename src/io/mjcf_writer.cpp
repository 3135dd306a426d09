#include "mjcf_writer.hpp"
#include "xml_text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace omniwbc::mjcf {

std::string v3(const Vec3& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }

std::string quat(const Mat3& R) {
  const Eigen::Vector4d q = rotationToQuaternionWxyz(R);
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q[0], q[1], q[2], q[3]);
}

void inertial(std::ostream& out, const std::string& pad, const Inertia& in) {
  if (in.mass > 0) {
    const Mat3& I = in.I_com;
    out << fmt::format("{}<inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{:.17g} {:.17g} {:.17g} {:.17g} "
                       "{:.17g} {:.17g}\"/>\n",
                       pad, v3(in.com), in.mass, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  } else {
    out << fmt::format("{}<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n", pad);
  }
}

void joint(std::ostream& out, const std::string& pad, const Model& m, int i, bool limits) {
  const auto& L = m.limits[i];
  const bool limited = limits && std::isfinite(L.q_min) && std::isfinite(L.q_max);
  out << fmt::format("{}<joint name=\"{}\" type=\"{}\" axis=\"{}\"{}/>\n", pad, detail::xmlEscape(m.joint_names[i]),
                     m.joint_type[i] == JointType::Revolute ? "hinge" : "slide", v3(m.joint_axis[i]),
                     limited ? fmt::format(" limited=\"true\" range=\"{:.17g} {:.17g}\"", L.q_min, L.q_max)
                             : std::string(" limited=\"false\""));
}

void sites(std::ostream& out, const std::string& pad, const Model& m, int i) {
  for (const auto& f : m.frames)
    if (f.body == i)
      out << fmt::format("{}<site name=\"{}\" pos=\"{}\" quat=\"{}\" size=\"0.01\"/>\n", pad, detail::xmlEscape(f.name),
                         v3(f.placement.p), quat(f.placement.R));
}

void linkShapes(std::ostream& out, const std::string& pad, const Model& m, int i, double radius) {
  bool any = false;
  for (int c = 0; c < m.nv; ++c) {
    if (m.parent[c] != i) continue;
    const Vec3 to = m.joint_placement[c].p;
    any = true;
    if (to.norm() < radius)
      out << fmt::format("{}<geom class=\"link\" type=\"sphere\" size=\"{}\" pos=\"{}\"/>\n", pad, radius, v3(to / 2));
    else
      out << fmt::format("{}<geom class=\"link\" type=\"capsule\" size=\"{}\" fromto=\"0 0 0 {}\"/>\n", pad, radius,
                         v3(to));
  }
  // A leaf (the hand): a sphere around its centre of mass.
  if (!any) out << fmt::format("{}<geom class=\"link\" type=\"sphere\" size=\"{}\" pos=\"{}\"/>\n", pad, radius,
                               v3(m.body_inertia[i].com));
}

void bodyTree(std::ostream& out, const Model& m, int i, int depth, bool limits, double shapes) {
  const std::string pad(2 * depth + 4, ' ');
  const SE3& X = m.joint_placement[i];
  out << fmt::format("{}<body name=\"{}\" pos=\"{}\" quat=\"{}\">\n", pad, detail::xmlEscape(m.body_names[i]), v3(X.p), quat(X.R));
  joint(out, pad + "  ", m, i, limits);
  inertial(out, pad + "  ", m.body_inertia[i]);
  sites(out, pad + "  ", m, i);
  if (shapes > 0) linkShapes(out, pad + "  ", m, i, shapes);
  for (int c = 0; c < m.nv; ++c)
    if (m.parent[c] == i) bodyTree(out, m, c, depth + 1, limits, shapes);
  out << pad << "</body>\n";
}

}  // namespace omniwbc::mjcf
