#include <sstream>

#include <fmt/format.h>

#include "mjcf_writer.hpp"
#include "xml_text.hpp"
#include "omniwbc/io/robot_export.hpp"

namespace omniwbc {

std::string exportMjcf(const Model& m, const MjcfOptions& opt) {
  std::ostringstream out;
  out << fmt::format("<mujoco model=\"{}\">\n", detail::xmlEscape(m.name));
  out << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  out << fmt::format("  <option timestep=\"{}\" gravity=\"{}\" integrator=\"implicit\"/>\n", opt.timestep,
                     mjcf::v3(m.gravity));
  out << "  <worldbody>\n";
  for (int i = 0; i < m.nv; ++i)
    if (m.parent[i] < 0) mjcf::bodyTree(out, m, i, 0, opt.joint_limits, 0.0);
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

}  // namespace omniwbc
