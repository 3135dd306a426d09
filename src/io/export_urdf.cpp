// URDF of a model (robot_export.hpp). The visuals are the geoms of the MJCF
// physics model (export_mjcf_mecanum.cpp, mjcf_writer.cpp) read back from its
// text, so the two exports draw the same shapes from one source.
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "mjcf_writer.hpp"
#include "omniwbc/core/error.hpp"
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

// ---------------------------------------------------------------------------
// The visuals: the MJCF physics model's geoms per omniwbc body.

/// One URDF primitive in its link's frame.
struct Visual {
  enum class Type { Box, Cylinder, Sphere } type;
  SE3 pose;
  Vec3 size;  ///< box: full extents; cylinder: radius, length, 0; sphere: radius, 0, 0
  std::string rgba;
};

/// The model with index names (bK, jK, fK, wK): the MJCF writers do not escape
/// names, and index names lead each MJCF body back to its omniwbc body.
Model indexNamed(const Model& m) {
  Model c = m;
  c.name = "robot";
  for (int i = 0; i < c.nv; ++i) {
    c.body_names[i] = fmt::format("b{}", i);
    c.joint_names[i] = fmt::format("j{}", i);
  }
  for (std::size_t k = 0; k < c.frames.size(); ++k) c.frames[k].name = fmt::format("f{}", k);
  for (std::size_t k = 0; k < c.wheels.size(); ++k) c.wheels[k].name = fmt::format("w{}", k);
  return c;
}

/// The MJCF whose geoms are drawn: the mecanum physics model; without wheels,
/// the arm's capsules (mjcf::bodyTree with the link radius) on a bare chassis.
std::string shapesMjcf(const Model& indexed, const MecanumMjcfOptions& o) {
  if (indexed.n_base == Model::kBaseDofs && !indexed.wheels.empty()) return exportMjcfMecanum(indexed, o);
  std::ostringstream s;
  const bool mobile = indexed.n_base > 0;
  s << "<mujoco><worldbody>\n";
  if (mobile) s << fmt::format("<body name=\"b{}\">\n", Model::kChassisBody);
  for (int i = 0; i < indexed.nv; ++i)
    if (i >= indexed.n_base && indexed.parent[i] == (mobile ? Model::kChassisBody : -1))
      mjcf::bodyTree(s, indexed, i, 1, false, o.link_radius);
  if (mobile) s << "</body>\n";
  s << "</worldbody></mujoco>\n";
  return s.str();
}

/// An element of the MJCF text the writers produce: its attributes and child
/// elements (the writers put no text or entities in it: the names are index names).
struct XmlElement {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::vector<XmlElement> children;
  const char* attribute(const std::string& name) const {
    const auto it = attr.find(name);
    return it == attr.end() ? nullptr : it->second.c_str();
  }
  const XmlElement* child(const std::string& name) const {
    for (const XmlElement& c : children)
      if (c.tag == name) return &c;
    return nullptr;
  }
};

/// Reads the element at s[i] (after any declaration, comment or space); throws naming the offset.
XmlElement readElement(const std::string& s, std::size_t& i, const std::string& where) {
  auto fail = [&](const char* what) { throw Error(where, fmt::format("the physics model's MJCF: {} at offset {}", what, i)); };
  auto skip = [&] {
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      const char* end = s.compare(i, 2, "<?") == 0 ? "?>" : s.compare(i, 4, "<!--") == 0 ? "-->" : nullptr;
      if (!end) return;
      i = s.find(end, i);
      if (i == std::string::npos) fail("unterminated declaration or comment");
      i += std::string(end).size();
    }
  };
  auto name = [&] {
    const std::size_t b = i;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' || s[i] == '-')) ++i;
    if (i == b) fail("expected a name");
    return s.substr(b, i - b);
  };
  skip();
  if (i >= s.size() || s[i] != '<') fail("expected '<'");
  ++i;
  XmlElement e;
  e.tag = name();
  for (;;) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (s.compare(i, 2, "/>") == 0) {
      i += 2;
      return e;
    }
    if (i < s.size() && s[i] == '>') break;
    const std::string a = name();
    if (s.compare(i, 2, "=\"") != 0) fail("expected =\"");
    const std::size_t end = s.find('"', i + 2);
    if (end == std::string::npos) fail("unterminated attribute");
    e.attr[a] = s.substr(i + 2, end - i - 2);
    i = end + 1;
  }
  ++i;
  for (;;) {
    skip();
    if (s.compare(i, 2, "</") == 0) {
      i += 2;
      if (name() != e.tag || i >= s.size() || s[i] != '>') fail("mismatched closing tag");
      ++i;
      return e;
    }
    e.children.push_back(readElement(s, i, where));
  }
}

std::vector<double> numbers(const char* text) {
  std::vector<double> v;
  std::istringstream in(text ? text : "");
  for (double x; in >> x;) v.push_back(x);
  return v;
}

/// Geom attributes from <default>: "" the top level, else per class (nested classes inherit).
using Defaults = std::map<std::string, std::map<std::string, std::string>>;

void readDefaults(const XmlElement& d, const std::string& cls, std::map<std::string, std::string> inherited,
                  Defaults& out) {
  if (const XmlElement* g = d.child("geom"))
    for (const auto& [k, v] : g->attr) inherited[k] = v;
  out[cls] = inherited;
  for (const XmlElement& c : d.children)
    if (c.tag == "default") readDefaults(c, c.attribute("class") ? c.attribute("class") : cls, inherited, out);
}

/// A geom's attribute: its own, else its class', else the top-level default, else `fallback`.
std::string geomAttr(const XmlElement& g, const Defaults& d, const char* name, const char* fallback) {
  if (const char* v = g.attribute(name)) return v;
  const char* cls = g.attribute("class");
  for (const std::string& c : {std::string(cls ? cls : ""), std::string()}) {
    const auto it = d.find(c);
    if (it != d.end() && it->second.count(name)) return it->second.at(name);
  }
  return fallback;
}

/// pos and quat (w x y z) of an MJCF body or geom; the writers use no other orientation.
SE3 mjcfPose(const XmlElement& e, const std::string& where) {
  for (const char* other : {"euler", "axisangle", "xyaxes", "zaxis"})
    if (e.attribute(other)) throw Error(where, fmt::format("the MJCF orientation '{}' is not read", other));
  const std::vector<double> p = numbers(e.attribute("pos")), q = numbers(e.attribute("quat"));
  SE3 X = SE3::Identity();
  if (p.size() == 3) X.p = Vec3(p[0], p[1], p[2]);
  if (q.size() == 4) X.R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  return X;
}

/// K of an MJCF body named "bK" (indexNamed) with K < nv, or -1 (a wheel, a roller).
int bodyIndex(const XmlElement& body, int nv) {
  const std::string name = body.attribute("name") ? body.attribute("name") : "";
  if (name.size() < 2 || name.size() > 9 || name[0] != 'b' || name.find_first_not_of("0123456789", 1) != std::string::npos)
    return -1;
  const int k = std::stoi(name.substr(1));
  return k < nv ? k : -1;
}

/// Rotation taking z onto the unit vector d.
Mat3 zOnto(const Vec3& d) { return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix(); }

/// URDF primitives of one MJCF geom, `X` its body's pose in the link frame. URDF has
/// no capsule: a cylinder and a sphere at each end (a sphere for a zero-length one).
void addGeom(const XmlElement& g, const Defaults& d, const SE3& X, const std::string& where,
             std::vector<Visual>& out) {
  const std::string type = geomAttr(g, d, "type", "sphere"), rgba = geomAttr(g, d, "rgba", "0.5 0.5 0.5 1");
  const std::vector<double> size = numbers(geomAttr(g, d, "size", "").c_str());
  const std::vector<double> fromto = numbers(g.attribute("fromto"));
  if (type == "plane") return;  // the floor
  const std::size_t need = type == "box" ? 3 : type == "sphere" ? 1 : 2;
  if (size.size() < need && !(fromto.size() == 6 && !size.empty()))
    throw Error(where, fmt::format("geom of type '{}' has too few sizes", type));
  SE3 G = mjcfPose(g, where);
  double half = size.size() > 1 ? size[1] : 0.0;
  if (fromto.size() == 6) {
    const Vec3 a(fromto[0], fromto[1], fromto[2]), b(fromto[3], fromto[4], fromto[5]);
    half = (b - a).norm() / 2;
    G = SE3(half > 0 ? zOnto((b - a).normalized()) : Mat3::Identity(), (a + b) / 2);
  }
  const SE3 P = X * G;
  if (type == "box")
    out.push_back({Visual::Type::Box, P, 2 * Vec3(size[0], size[1], size[2]), rgba});
  else if (type == "sphere")
    out.push_back({Visual::Type::Sphere, P, Vec3(size[0], 0, 0), rgba});
  else if (type == "cylinder" || type == "capsule") {
    if (half > 0) out.push_back({Visual::Type::Cylinder, P, Vec3(size[0], 2 * half, 0), rgba});
    if (type == "capsule")
      for (const double s : half > 0 ? std::vector<double>{-half, half} : std::vector<double>{0.0})
        out.push_back({Visual::Type::Sphere, P * SE3(Mat3::Identity(), Vec3(0, 0, s)), Vec3(size[0], 0, 0), rgba});
  } else {
    throw Error(where, fmt::format("the MJCF geom type '{}' has no URDF shape", type));
  }
}

/// The geoms under an MJCF body go to the omniwbc body `link` (pose `X` of this
/// MJCF body in it); a child body named bK starts body K, any other (a wheel, a
/// roller) belongs to the same link.
void readBody(const XmlElement& body, const Model& m, int link, const SE3& X, const Defaults& d,
              std::vector<std::vector<Visual>>& out) {
  const std::string where = m.source + ": URDF visuals of link '" + m.body_names[link] + "'";
  for (const XmlElement& e : body.children) {
    if (e.tag == "geom") addGeom(e, d, X, where, out[link]);
    if (e.tag != "body") continue;
    const int k = bodyIndex(e, m.nv);
    if (k >= 0) readBody(e, m, k, SE3::Identity(), d, out);
    else readBody(e, m, link, X * mjcfPose(e, where), d, out);
  }
}

/// The visuals of every body of the model (index = body).
std::vector<std::vector<Visual>> modelVisuals(const Model& m, const MecanumMjcfOptions& o) {
  const std::string where = m.source + ": URDF visuals";
  const std::string text = shapesMjcf(indexNamed(m), o);
  std::size_t at = 0;
  const XmlElement root = readElement(text, at, where);
  Defaults d;
  if (const XmlElement* def = root.child("default")) readDefaults(*def, "", {}, d);
  std::vector<std::vector<Visual>> out(static_cast<std::size_t>(m.nv));
  const XmlElement* world = root.child("worldbody");
  if (!world) throw Error(where, "the physics model's MJCF has no worldbody");
  for (const XmlElement& b : world->children) {
    if (b.tag != "body") continue;
    const int k = bodyIndex(b, m.nv);
    if (k < 0) throw Error(where, "a body under the physics model's world is no omniwbc body");
    readBody(b, m, k, SE3::Identity(), d, out);
  }
  return out;
}

/// <visual> elements of one link; materials by colour ("omniwbc_<k>", declared once at the top).
std::string visualsXml(const std::vector<Visual>& vs, std::map<std::string, int>& materials) {
  std::string s;
  for (const Visual& v : vs) {
    const auto it = materials.emplace(v.rgba, static_cast<int>(materials.size())).first;
    std::string geom;
    if (v.type == Visual::Type::Box) geom = fmt::format("<box size=\"{}\"/>", v3(v.size));
    else if (v.type == Visual::Type::Cylinder)
      geom = fmt::format("<cylinder radius=\"{:.17g}\" length=\"{:.17g}\"/>", v.size[0], v.size[1]);
    else geom = fmt::format("<sphere radius=\"{:.17g}\"/>", v.size[0]);
    s += fmt::format("<visual>{}<geometry>{}</geometry><material name=\"omniwbc_{}\"/></visual>", origin(v.pose),
                     geom, it->second);
  }
  return s;
}

std::string inertialXml(const Inertia& in) {
  if (!(in.mass > 0)) return "";
  const Mat3& I = in.I_com;
  return fmt::format("<inertial><origin xyz=\"{}\" rpy=\"0 0 0\"/><mass value=\"{:.17g}\"/><inertia ixx=\"{:.17g}\" "
                     "ixy=\"{:.17g}\" ixz=\"{:.17g}\" iyy=\"{:.17g}\" iyz=\"{:.17g}\" izz=\"{:.17g}\"/></inertial>",
                     v3(in.com), in.mass, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
}

std::string jointXml(const Model& m, int i, const std::string& parent, const SE3& placement) {
  const auto& L = m.limits[i];
  const bool revolute = m.joint_type[i] == JointType::Revolute;
  const bool continuous = revolute && !std::isfinite(L.q_min) && !std::isfinite(L.q_max);
  return fmt::format("  <joint name=\"{}\" type=\"{}\"><parent link=\"{}\"/><child link=\"{}\"/>{}<axis xyz=\"{}\"/>"
                     "<limit lower=\"{:.17g}\" upper=\"{:.17g}\" effort=\"{:.17g}\" velocity=\"{:.17g}\"/></joint>\n",
                     xmlEscape(m.joint_names[i]), continuous ? "continuous" : revolute ? "revolute" : "prismatic",
                     xmlEscape(parent), xmlEscape(m.body_names[i]), origin(placement), v3(m.joint_axis[i]),
                     finiteOr(L.q_min, -1e9), finiteOr(L.q_max, 1e9), finiteOr(L.tau_max, 0.0), finiteOr(L.qd_max, 0.0));
}
}  // namespace

std::string exportUrdf(const Model& m) { return exportUrdfWith(m, UrdfOptions{}); }

std::string exportUrdfWith(const Model& m, const UrdfOptions& o) {
  if (o.floating_base && m.n_base != Model::kBaseDofs)
    throw Error(m.source, "URDF export: a floating base needs the planar base (the model has none)");
  // Bodies before `first` (and their joints up to the root) are left out with a floating base.
  const int first = o.floating_base ? Model::kChassisBody : 0;
  const std::vector<std::vector<Visual>> visuals =
      o.visuals ? modelVisuals(m, o.shapes) : std::vector<std::vector<Visual>>(static_cast<std::size_t>(m.nv));
  std::map<std::string, int> materials;
  std::ostringstream body;
  // A is a frame of its own on the chassis (not the chassis link itself).
  const bool a_link = m.arm_base_frame >= 0 && m.n_base > 0 && m.frames[m.arm_base_frame].body == m.parent[m.n_base] &&
                      m.frames[m.arm_base_frame].name != m.body_names[m.frames[m.arm_base_frame].body];
  if (!o.floating_base) body << "  <link name=\"world\"/>\n";
  for (int i = first; i < m.nv; ++i) {
    body << fmt::format("  <link name=\"{}\">{}{}</link>\n", xmlEscape(m.body_names[i]), inertialXml(m.body_inertia[i]),
                        visualsXml(visuals[i], materials));
    if (i == first && o.floating_base) continue;  // the root link
    // The first arm joint hangs on the arm base frame A's link (so a reader finds A again).
    const bool on_A = i == m.n_base && m.n_base > 0 && a_link;
    const std::string parent = m.parent[i] < 0 ? "world" : on_A ? m.frames[m.arm_base_frame].name : m.body_names[m.parent[i]];
    const SE3 placement = on_A ? m.frames[m.arm_base_frame].placement.inverse() * m.joint_placement[i] : m.joint_placement[i];
    body << jointXml(m, i, parent, placement);
  }
  for (const auto& f : m.frames) {
    if (f.name == m.body_names[f.body] || f.body < first) continue;  // the body's own link, or left out
    body << fmt::format("  <link name=\"{}\"/>\n  <joint name=\"{}_fixed\" type=\"fixed\"><parent link=\"{}\"/>"
                        "<child link=\"{}\"/>{}</joint>\n",
                        xmlEscape(f.name), xmlEscape(f.name), xmlEscape(m.body_names[f.body]), xmlEscape(f.name),
                        origin(f.placement));
  }
  std::ostringstream out;
  out << fmt::format("<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n", xmlEscape(m.name));
  std::vector<const std::string*> by_index(materials.size());
  for (const auto& [rgba, k] : materials) by_index[static_cast<std::size_t>(k)] = &rgba;
  for (std::size_t k = 0; k < by_index.size(); ++k)
    out << fmt::format("  <material name=\"omniwbc_{}\"><color rgba=\"{}\"/></material>\n", k, xmlEscape(*by_index[k]));
  out << body.str() << "</robot>\n";
  return out.str();
}

}  // namespace omniwbc
