#include <functional>
#include <sstream>

#include <fmt/format.h>

#include "omniwbc/description/robot_export.hpp"

namespace omniwbc {

namespace {
std::string v3(const Vec3& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }
std::string quat(const Mat3& R) {
  const Eigen::Vector4d q = rotationToQuaternionWxyz(R);
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q[0], q[1], q[2], q[3]);
}
}  // namespace

std::string exportMjcf(const Model& m, const MjcfOptions& opt) {
  std::ostringstream out;
  out << fmt::format("<mujoco model=\"{}\">\n", m.name);
  out << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  out << fmt::format("  <option timestep=\"{}\" gravity=\"{}\" integrator=\"implicit\"/>\n", opt.timestep,
                     v3(m.gravity));
  out << "  <worldbody>\n";
  std::vector<std::vector<int>> children(m.nv);
  std::vector<int> roots;
  for (int i = 0; i < m.nv; ++i) (m.parent[i] < 0 ? roots : children[m.parent[i]]).push_back(i);
  std::function<void(int, int)> body = [&](int i, int depth) {
    const std::string pad(2 * depth + 4, ' ');
    const SE3& X = m.joint_placement[i];
    out << fmt::format("{}<body name=\"{}\" pos=\"{}\" quat=\"{}\">\n", pad, m.body_names[i], v3(X.p), quat(X.R));
    const auto& L = m.limits[i];
    const bool limited = opt.joint_limits && std::isfinite(L.q_min) && std::isfinite(L.q_max);
    out << fmt::format("{}  <joint name=\"{}\" type=\"{}\" axis=\"{}\"{}/>\n", pad, m.joint_names[i],
                       m.joint_type[i] == JointType::Revolute ? "hinge" : "slide", v3(m.joint_axis[i]),
                       limited ? fmt::format(" limited=\"true\" range=\"{:.17g} {:.17g}\"", L.q_min, L.q_max)
                               : std::string(" limited=\"false\""));
    const Inertia& in = m.body_inertia[i];
    if (in.mass > 0) {
      const Mat3& I = in.I_com;
      out << fmt::format("{}  <inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{:.17g} {:.17g} {:.17g} {:.17g} "
                         "{:.17g} {:.17g}\"/>\n",
                         pad, v3(in.com), in.mass, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    } else {
      // MuJoCo needs a positive mass on a moving body: a negligible one (1e-9 kg).
      out << fmt::format("{}  <inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n", pad);
    }
    for (const auto& f : m.frames)
      if (f.body == i)
        out << fmt::format("{}  <site name=\"{}\" pos=\"{}\" quat=\"{}\" size=\"0.01\"/>\n", pad, f.name,
                           v3(f.placement.p), quat(f.placement.R));
    for (int c : children[i]) body(c, depth + 1);
    out << pad << "</body>\n";
  };
  for (int r : roots) body(r, 0);
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

}  // namespace omniwbc
