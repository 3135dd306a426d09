// URDF import (liburdfdom). The first three movable joints are the planar base
// (prismatic x, prismatic y, revolute z about the world axes); fixed joints are
// merged into their parent body; every moving link's inertial counts.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cctype>
#include <charconv>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/model/inertia_check.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/model/model_builder.hpp"

namespace omniwbc {

namespace {

// ---- Strict numbers: a scan of the XML text before urdfdom reads it -------------
// urdfdom drops an <inertial> whose numbers it cannot parse (mass="nan" became a
// massless link) and takes any finite value; this scan refuses, with the line and
// column of the attribute, every number urdfdom reads that is not one plain
// decimal number, finite and within the range docs/robot-format.md states, a
// repeated element urdfdom would read only once, and files beyond the size limits.

constexpr std::size_t kMaxUrdfBytes = 16u << 20;  // 16 MiB
constexpr int kMaxXmlDepth = 64;                  // URDF elements nest about 5 deep
constexpr int kMaxUrdfLinks = 1000, kMaxUrdfJoints = 1000;
constexpr double kMaxLength = 1e3;       // m: positions, sizes, and radians for angles
constexpr double kMaxMass = 1e6;         // kg
constexpr double kMaxInertia = 1e6;      // kg m^2
constexpr double kMaxLimit = 1e10;       // joint position, speed and effort limits (export writes 1e9 for none)

/// How a numeric attribute is checked: `count` numbers each within [lo, hi].
struct NumberRule {
  const char* attribute;
  int count;
  double lo, hi;
  const char* range;  // the range as the message states it
  bool required;
};

constexpr NumberRule kXyz{"xyz", 3, -kMaxLength, kMaxLength, "within +-1000 m", false};
constexpr NumberRule kRpy{"rpy", 3, -kMaxLength, kMaxLength, "within +-1000 rad", false};

/// The numeric attributes urdfdom reads, by element and parent element.
std::vector<NumberRule> numberRules(const std::string& parent, const std::string& element) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (element == "origin" && (parent == "inertial" || parent == "joint" || parent == "visual" || parent == "collision"))
    return {kXyz, kRpy};
  if (parent == "inertial" && element == "mass") return {{"value", 1, 0, kMaxMass, "in [0, 1e6] kg", true}};
  if (parent == "inertial" && element == "inertia") {
    std::vector<NumberRule> r;
    for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
      r.push_back({a, 1, -kMaxInertia, kMaxInertia, "within +-1e6 kg m^2", true});
    return r;
  }
  if (parent == "joint") {
    if (element == "axis") return {{"xyz", 3, -kMaxLength, kMaxLength, "within +-1000", false}};
    if (element == "limit")
      return {{"lower", 1, -kMaxLimit, kMaxLimit, "within +-1e10", false},
              {"upper", 1, -kMaxLimit, kMaxLimit, "within +-1e10", false},
              {"effort", 1, 0, kMaxLimit, "in [0, 1e10] (0: unlimited)", false},
              {"velocity", 1, 0, kMaxLimit, "in [0, 1e10] (0: unlimited)", false}};
    if (element == "dynamics")
      return {{"damping", 1, 0, kMaxLimit, "in [0, 1e10]", false}, {"friction", 1, 0, kMaxLimit, "in [0, 1e10]", false}};
    if (element == "calibration")
      return {{"rising", 1, -inf, inf, "finite", false}, {"falling", 1, -inf, inf, "finite", false}};
    if (element == "safety_controller")
      return {{"soft_lower_limit", 1, -inf, inf, "finite", false},
              {"soft_upper_limit", 1, -inf, inf, "finite", false},
              {"k_position", 1, -inf, inf, "finite", false},
              {"k_velocity", 1, -inf, inf, "finite", false}};
    if (element == "mimic")
      return {{"multiplier", 1, -inf, inf, "finite", false}, {"offset", 1, -inf, inf, "finite", false}};
  }
  if (parent == "geometry") {
    if (element == "box") return {{"size", 3, 0, kMaxLength, "in [0, 1000] m", false}};
    if (element == "cylinder" || element == "capsule")
      return {{"radius", 1, 0, kMaxLength, "in [0, 1000] m", false}, {"length", 1, 0, kMaxLength, "in [0, 1000] m", false}};
    if (element == "sphere") return {{"radius", 1, 0, kMaxLength, "in [0, 1000] m", false}};
    if (element == "mesh") return {{"scale", 3, -kMaxLength, kMaxLength, "within +-1000", false}};
  }
  if (parent == "material" && element == "color") return {{"rgba", 4, 0, 1, "in [0, 1]", false}};
  return {};
}

/// Children urdfdom reads once (the first): a second one is refused.
bool singleChild(const std::string& parent, const std::string& element) {
  static const std::set<std::pair<std::string, std::string>> single{
      {"link", "inertial"},          {"inertial", "origin"},   {"inertial", "mass"},      {"inertial", "inertia"},
      {"joint", "origin"},           {"joint", "axis"},        {"joint", "limit"},        {"joint", "parent"},
      {"joint", "child"},            {"joint", "dynamics"},    {"joint", "calibration"},  {"joint", "mimic"},
      {"joint", "safety_controller"}, {"visual", "origin"},    {"visual", "geometry"},    {"collision", "origin"},
      {"collision", "geometry"}};
  return single.count({parent, element}) > 0;
}

/// One plain decimal number: [+-] digits [. digits] [e [+-] digits], finite and representable.
std::optional<double> strictNumber(std::string_view s, std::string& why) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) {
    std::string lower;
    for (const char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::string_view l = lower;
    const std::string_view bare = !l.empty() && (l[0] == '+' || l[0] == '-') ? l.substr(1) : l;
    if (bare == "nan" || bare == "inf" || bare == "infinity") why = "is not a finite number";
    else if (s.find_first_of(" \t\r\n") != std::string_view::npos) why = "is not a number (write one number, no spaces)";
    else why = s.empty() ? "is not a number (empty)" : "is not a number";
    return std::nullopt;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) {
      why = "is not a number";
      return std::nullopt;
    }
  }
  if (i != s.size()) {
    why = s.find_first_of(" \t\r\n") != std::string_view::npos ? "is not a number (write one number, no spaces)"
                                                                 : "is not a number (text after the number)";
    return std::nullopt;
  }
  double v = 0;
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range || end != s.data() + s.size()) {
    why = "is out of the range of a double";
    return std::nullopt;
  }
  return v;
}

struct XmlAttribute {
  std::string name, value;
  std::size_t offset;  // of the attribute's name
};

class UrdfScan {
 public:
  UrdfScan(const std::string& xml, const std::string& source) : x_(xml), source_(source) {}

  void run() {
    if (x_.size() > kMaxUrdfBytes)
      throw Error(source_, fmt::format("the file has {} bytes, more than the limit of {} (16 MiB)", x_.size(),
                                       kMaxUrdfBytes));
    while (i_ < x_.size()) {
      const std::size_t lt = x_.find('<', i_);
      if (lt == std::string::npos) break;
      i_ = lt;
      if (startsWith("<!--")) skipPast("-->", lt);
      else if (startsWith("<![CDATA[")) skipPast("]]>", lt);
      else if (startsWith("<?")) skipPast("?>", lt);
      else if (startsWith("<!")) skipDeclaration(lt);
      else if (startsWith("</")) endTag(lt);
      else startTag(lt);
    }
    if (!stack_.empty()) malformed(x_.size(), "element <" + stack_.back().name + "> is not closed");
  }

 private:
  struct Open {
    std::string name, label;
    std::set<std::string> children;  // single children seen
  };

  bool startsWith(const char* s) const { return x_.compare(i_, std::strlen(s), s) == 0; }

  /// "file:line:col" of an offset (offsets are asked in increasing order).
  std::string at(std::size_t offset) {
    if (offset < counted_) counted_ = line_start_ = 0, line_ = 1;
    for (; counted_ < offset && counted_ < x_.size(); ++counted_)
      if (x_[counted_] == '\n') ++line_, line_start_ = counted_ + 1;
    return fmt::format("{}:{}:{}", source_, line_, offset - line_start_ + 1);
  }

  [[noreturn]] void malformed(std::size_t offset, const std::string& what) {
    throw Error(at(offset), "invalid URDF: malformed XML: " + what);
  }

  void skipPast(const char* end, std::size_t from) {
    const std::size_t e = x_.find(end, i_);
    if (e == std::string::npos) malformed(from, std::string("no closing '") + end + "'");
    i_ = e + std::strlen(end);
  }

  void skipDeclaration(std::size_t from) {  // <!DOCTYPE ...> with an optional [internal subset]
    int brackets = 0;
    for (++i_; i_ < x_.size(); ++i_) {
      const char c = x_[i_];
      if (c == '[') ++brackets;
      else if (c == ']') --brackets;
      else if (c == '>' && brackets <= 0) {
        ++i_;
        return;
      }
    }
    malformed(from, "no closing '>' of a declaration");
  }

  static bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static bool nameChar(char c) { return !space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\''; }

  std::string readName() {
    const std::size_t b = i_;
    while (i_ < x_.size() && nameChar(x_[i_])) ++i_;
    return x_.substr(b, i_ - b);
  }
  void skipSpace() {
    while (i_ < x_.size() && space(x_[i_])) ++i_;
  }

  void endTag(std::size_t from) {
    i_ += 2;
    const std::string name = readName();
    skipSpace();
    if (i_ >= x_.size() || x_[i_] != '>') malformed(from, "end tag </" + name + "> without '>'");
    ++i_;
    if (stack_.empty() || stack_.back().name != name) malformed(from, "unexpected end tag </" + name + ">");
    stack_.pop_back();
  }

  void startTag(std::size_t from) {
    ++i_;
    const std::string name = readName();
    if (name.empty()) malformed(from, "'<' without an element name");
    std::vector<XmlAttribute> attrs;
    bool closed = false;
    for (;;) {
      skipSpace();
      if (i_ >= x_.size()) malformed(from, "element <" + name + "> without '>'");
      if (x_[i_] == '>') {
        ++i_;
        break;
      }
      if (x_[i_] == '/' && i_ + 1 < x_.size() && x_[i_ + 1] == '>') {
        i_ += 2;
        closed = true;
        break;
      }
      XmlAttribute a;
      a.offset = i_;
      a.name = readName();
      skipSpace();
      if (a.name.empty() || i_ >= x_.size() || x_[i_] != '=')
        malformed(a.offset, "attribute of <" + name + "> without '=\"value\"'");
      ++i_;
      skipSpace();
      if (i_ >= x_.size() || (x_[i_] != '"' && x_[i_] != '\''))
        malformed(a.offset, "the value of attribute '" + a.name + "' of <" + name + "> is not quoted");
      const char quote = x_[i_++];
      const std::size_t e = x_.find(quote, i_);
      if (e == std::string::npos) malformed(a.offset, "the value of attribute '" + a.name + "' is not closed");
      a.value = x_.substr(i_, e - i_);
      i_ = e + 1;
      for (const XmlAttribute& other : attrs)
        if (other.name == a.name) malformed(a.offset, "attribute '" + a.name + "' of <" + name + "> given twice");
      attrs.push_back(std::move(a));
    }
    element(from, name, attrs);
    if (!closed) {
      if (static_cast<int>(stack_.size()) >= kMaxXmlDepth)
        throw Error(at(from), fmt::format("invalid URDF: elements nested more than {} deep", kMaxXmlDepth));
      std::string label = "<" + name + ">";
      for (const XmlAttribute& a : attrs)
        if (a.name == "name" && (name == "link" || name == "joint" || name == "material"))
          label = name + " '" + a.value + "'";
      stack_.push_back({name, label, {}});
    }
  }

  std::string path(const std::string& element) const {
    std::string p;
    for (std::size_t k = 1; k < stack_.size(); ++k) p += stack_[k].label + " > ";  // below <robot>
    return p + "<" + element + ">";
  }

  void element(std::size_t from, const std::string& name, const std::vector<XmlAttribute>& attrs) {
    if (stack_.size() == 1 && name == "link" && ++links_ > kMaxUrdfLinks)
      throw Error(at(from), fmt::format("more than {} links (the limit of the URDF reader)", kMaxUrdfLinks));
    if (stack_.size() == 1 && name == "joint" && ++joints_ > kMaxUrdfJoints)
      throw Error(at(from), fmt::format("more than {} joints (the limit of the URDF reader)", kMaxUrdfJoints));
    if (stack_.empty()) return;
    Open& parent = stack_.back();
    if (singleChild(parent.name, name) && !parent.children.insert(name).second)
      throw Error(at(from), path(name) + ": a second <" + name + "> (URDF allows one; urdfdom would read only the first)");
    std::optional<double> lower, upper;
    std::size_t upper_offset = 0;
    const XmlAttribute* axis = nullptr;
    std::vector<double> axis_value;
    for (const NumberRule& rule : numberRules(parent.name, name)) {
      const XmlAttribute* a = nullptr;
      for (const XmlAttribute& c : attrs)
        if (c.name == rule.attribute) a = &c;
      if (!a) {
        if (rule.required) throw Error(at(from), path(name) + ": attribute '" + rule.attribute + "' is missing");
        continue;
      }
      const std::vector<double> v = numbers(*a, name, rule);
      if (name == "limit" && rule.attribute == std::string("lower")) lower = v[0];
      if (name == "limit" && rule.attribute == std::string("upper")) upper = v[0], upper_offset = a->offset;
      if (name == "axis") axis = a, axis_value = v;
    }
    if (axis && axis_value == std::vector<double>{0, 0, 0})
      throw Error(at(axis->offset) + ": " + path(name) + ", attribute 'xyz'", "the joint axis must not be zero");
    if (lower && upper && *lower > *upper)
      throw Error(at(upper_offset), path(name) + fmt::format(": lower > upper ({} > {})", *lower, *upper));
  }

  std::vector<double> numbers(const XmlAttribute& a, const std::string& element, const NumberRule& rule) {
    const std::string where_suffix = path(element) + ", attribute '" + a.name + "'";
    auto fail = [&](const std::string& problem) -> void { throw Error(at(a.offset) + ": " + where_suffix, problem); };
    if (a.value.find('&') != std::string::npos) fail("'" + a.value + "': write the number without entities");
    std::vector<std::string_view> tokens;
    const std::string_view s = a.value;
    if (rule.count == 1) {
      tokens.push_back(s);  // urdfdom takes no spaces after a single number
    } else {
      for (std::size_t k = 0; k < s.size();) {  // urdfdom splits at spaces only (a tab is no separator)
        while (k < s.size() && s[k] == ' ') ++k;
        const std::size_t b = k;
        while (k < s.size() && s[k] != ' ') ++k;
        if (k > b) tokens.push_back(s.substr(b, k - b));
      }
    }
    if (static_cast<int>(tokens.size()) != rule.count)
      fail(fmt::format("'{}' must be {} number{}", a.value, rule.count, rule.count == 1 ? "" : "s"));
    std::vector<double> out;
    for (const std::string_view t : tokens) {
      std::string why;
      const std::optional<double> v = strictNumber(t, why);
      if (!v) fail("'" + std::string(t) + "' " + why);
      if (element == "mass" && *v < 0) fail(fmt::format("negative mass ({} kg)", std::string(t)));
      if (!(*v >= rule.lo && *v <= rule.hi))
        fail(fmt::format("{} is out of range: must be {}", std::string(t), rule.range));
      out.push_back(*v);
    }
    return out;
  }

  const std::string& x_;
  const std::string& source_;
  std::size_t i_ = 0, counted_ = 0, line_start_ = 0;
  int line_ = 1, links_ = 0, joints_ = 0;
  std::vector<Open> stack_;
};

/// Collects urdfdom's console messages so they can be reported in the error.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors += (errors.empty() ? "" : "; ") + text;
  }
  std::string messages, errors;  // warnings and errors; errors alone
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
  UrdfScan(xml, source).run();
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
  // urdfdom reports some errors and carries on without the element (an <inertial> it
  // cannot read becomes a massless link): any error it reports refuses the file.
  if (!capture.errors.empty()) throw Error(source, "invalid URDF: " + capture.errors);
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
