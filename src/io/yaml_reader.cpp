#include "yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/model/inertia_check.hpp"

namespace omniwbc::detail {

namespace {
std::optional<double> parseAtom(const std::string& s) {
  if (s == "pi") return M_PI;
  if (s.empty()) return std::nullopt;
  std::size_t used = 0;
  try {
    const double v = std::stod(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

std::optional<double> parseExpression(std::string s) {
  std::string t;
  for (char c : s)
    if (c != ' ') t += c;
  if (t == ".nan" || t == ".NaN" || t == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == ".inf" || t == "+.inf" || t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-.inf" || t == "-inf") return -std::numeric_limits<double>::infinity();
  double sign = 1.0;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    if (t[0] == '-') sign = -1.0;
    t = t.substr(1);
  }
  const auto op = t.find_first_of("*/");
  if (op == std::string::npos) {
    const auto v = parseAtom(t);
    return v ? std::optional<double>(sign * *v) : std::nullopt;
  }
  const auto a = parseAtom(t.substr(0, op));
  const auto b = parseAtom(t.substr(op + 1));
  if (!a || !b) return std::nullopt;
  if (t[op] == '/' && *b == 0.0) return std::nullopt;
  return sign * (t[op] == '*' ? *a * *b : *a / *b);
}

// ---- One pass over the parse events: what YAML::Load would accept silently ------
// yaml-cpp keeps the first of two equal keys and ignores the second; it reads the
// first document only; it has no merge keys (`<<` is an ordinary key to it). The
// pass refuses each of those, keys that are not plain scalars, an alias inside its
// own anchor, and a document that expands (through aliases) to more than
// kMaxYamlValues values, and lists and mappings nested more than kMaxYamlDepth
// deep, each with the file, line and column and the field. It runs before
// YAML::Load builds the tree (the events come as yaml-cpp parses), so a refused
// document is never held in memory whole.

constexpr std::size_t kMaxYamlValues = 1'000'000;
constexpr std::size_t kMaxYamlDepth = 64;  // the readers' files nest about 6 deep

class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(const std::string& source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnAnchor(const YAML::Mark&, const std::string& name) override { pending_anchor_ = name; }

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (keyPosition()) fail(mark, stack_.back().path, "a key must be a plain name (this one is empty)");
    const std::string p = place();
    value(mark, anchor, p, 1);
    done();
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (keyPosition()) fail(mark, stack_.back().path, "a key must be a plain name, not an alias");
    const std::string p = place();
    const std::string name = anchorName(anchor);
    if (open_anchors_.count(anchor)) fail(mark, p, "alias *" + name + " inside its own anchor &" + name);
    const auto size = anchor_size_.find(anchor);
    grow(mark, p, size == anchor_size_.end() ? 1 : size->second);
    done();
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& text) override {
    if (keyPosition()) {
      Container& map = stack_.back();
      const std::string path = join(map.path, text);
      if (anchor) fail(mark, path, "a key must be a plain name, without an anchor");
      if (text == "<<" && tag == "?")
        fail(mark, path, "merge keys (<<) are not supported: write the keys out (an alias *name may stand for a "
                         "whole value)");
      const auto [it, fresh] = map.keys.emplace(text, mark);
      if (!fresh)
        fail(mark, path, fmt::format("duplicate key '{}' (first at line {}:{}); each key may appear once",
                                     text, it->second.line + 1, it->second.column + 1));
      map.key = text;
      map.expect_key = false;
      grow(mark, path, 1);
      return;
    }
    const std::string p = place();
    value(mark, anchor, p, 1);
    done();
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Container {
    bool map;
    std::string path;
    YAML::anchor_t anchor;
    std::size_t start;  // values counted before it
    std::map<std::string, YAML::Mark> keys;
    std::string key;
    bool expect_key = true;
    std::size_t index = 0;
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& path, const std::string& problem) const {
    std::string where = fmt::format("{}:{}:{}", source_, mark.line + 1, mark.column + 1);
    if (!path.empty()) where += ": field '" + path + "'";
    throw Error(where, problem);
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  bool keyPosition() const { return !stack_.empty() && stack_.back().map && stack_.back().expect_key; }
  /// The field path of the value that starts now.
  std::string place() const {
    if (stack_.empty()) return "";
    const Container& c = stack_.back();
    if (!c.map) return fmt::format("{}[{}]", c.path, c.index);
    return join(c.path, c.key);
  }
  std::string anchorName(YAML::anchor_t anchor) const {
    const auto it = anchor_names_.find(anchor);
    return it == anchor_names_.end() ? std::to_string(anchor) : it->second;
  }
  void grow(const YAML::Mark& mark, const std::string& path, std::size_t n) {
    values_ += n;
    if (values_ > kMaxYamlValues)
      fail(mark, path, fmt::format("the document has more than {} values (aliases counted as often as they are "
                                   "used): the limit of the readers", kMaxYamlValues));
  }
  void bindAnchor(YAML::anchor_t anchor) {
    if (!anchor) return;
    anchor_names_[anchor] = pending_anchor_;
    pending_anchor_.clear();
  }
  void value(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& path, std::size_t n) {
    bindAnchor(anchor);
    grow(mark, path, n);
    if (anchor) anchor_size_[anchor] = n;
  }
  /// A value is complete: the enclosing container moves on.
  void done() {
    if (stack_.empty()) return;
    Container& c = stack_.back();
    if (c.map) c.expect_key = true;
    else ++c.index;
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    if (keyPosition())
      fail(mark, stack_.back().path, "a key must be a plain name, not a list or a mapping");
    const std::string p = place();
    bindAnchor(anchor);
    grow(mark, p, 1);
    if (stack_.size() >= kMaxYamlDepth)
      fail(mark, p, fmt::format("lists and mappings nested more than {} deep (the limit of the readers)", kMaxYamlDepth));
    if (anchor) open_anchors_.insert(anchor);
    stack_.push_back({map, p, anchor, values_ - 1, {}, {}, true, 0});
  }
  void close() {
    const Container c = std::move(stack_.back());
    stack_.pop_back();
    if (c.anchor) {
      open_anchors_.erase(c.anchor);
      anchor_size_[c.anchor] = values_ - c.start;
    }
    done();
  }

  const std::string& source_;
  std::vector<Container> stack_;
  std::map<YAML::anchor_t, std::size_t> anchor_size_;
  std::map<YAML::anchor_t, std::string> anchor_names_;
  std::set<YAML::anchor_t> open_anchors_;
  std::string pending_anchor_;
  std::size_t values_ = 0;
};

void checkStructure(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StructureCheck check(source);
  if (!parser.HandleNextDocument(check)) return;
  // A second document: yaml-cpp's Load would read the first only.
  struct FirstMark : YAML::EventHandler {
    YAML::Mark mark;
    bool seen = false;
    void OnDocumentStart(const YAML::Mark& m) override { mark = m, seen = true; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } next;
  if (parser.HandleNextDocument(next))
    throw Error(fmt::format("{}:{}:{}", source, next.mark.line + 1, next.mark.column + 1),
                "a second YAML document ('---'): a file holds one");
}
}  // namespace

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    checkStructure(text, source_);  // first: refuses before the tree is built
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}:{}", source_, e.mark.line + 1, e.mark.column + 1), "YAML syntax: " + e.msg);
  }
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void YamlReader::fail(const YAML::Node& node, const std::string& path, const std::string& problem) const {
  std::string where = source_;
  if (node.IsDefined() && node.Mark().line >= 0)
    where += fmt::format(":{}:{}", node.Mark().line + 1, node.Mark().column + 1);
  if (!path.empty()) where += ": field '" + path + "'";
  throw Error(where, problem);
}

void YamlReader::requireMap(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(node, path, "must be a mapping of keys to values");
}

void YamlReader::requireSequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) fail(node, path, "must be a list");
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& key, const std::string& path) const {
  requireMap(map, path);
  const YAML::Node child = map[key];
  if (!child.IsDefined() || child.IsNull()) fail(map, join(path, key), "is missing");
  return child;
}

void YamlReader::allowOnly(const YAML::Node& map, const std::string& path,
                           std::initializer_list<const char*> keys) const {
  allowOnly(map, path, std::vector<const char*>(keys));
}

void YamlReader::allowOnly(const YAML::Node& map, const std::string& path, const std::vector<const char*>& keys) const {
  requireMap(map, path);
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool known = false;
    std::string list;
    for (const char* allowed : keys) {
      known = known || k == allowed;
      list += list.empty() ? allowed : std::string(", ") + allowed;
    }
    if (!known) fail(kv.first, join(path, k), "unknown key (expected one of: " + list + ")");
  }
}

double YamlReader::finiteNumber(const YAML::Node& node, const std::string& path, bool allow_inf) const {
  if (!node.IsScalar()) fail(node, path, "must be a number");
  const auto v = parseExpression(node.Scalar());
  if (!v) fail(node, path, "'" + node.Scalar() + "' is not a number");
  if (std::isnan(*v) || (!allow_inf && std::isinf(*v))) fail(node, path, "must be a finite number");
  return *v;
}

std::string YamlReader::boundText(double bound) {
  const double e = std::round(std::log10(bound));
  if (bound >= 1e4 && bound == std::pow(10.0, e)) return fmt::format("1e{}", static_cast<int>(e));
  return fmt::format("{:g}", bound);
}

double YamlReader::number(const YAML::Node& node, const std::string& path, bool allow_inf) const {
  const double v = finiteNumber(node, path, allow_inf);
  if (std::isfinite(v) && std::abs(v) > kMaxNumber)
    fail(node, path, fmt::format("{} is out of range: a number must be within +-{}{}", node.Scalar(),
                                 boundText(kMaxNumber), allow_inf ? " (or .inf)" : ""));
  return v;
}

double YamlReader::bounded(const YAML::Node& node, const std::string& path, double bound, const char* unit) const {
  const double v = finiteNumber(node, path, false);
  if (std::abs(v) > bound)
    fail(node, path, fmt::format("{} is out of range: must be within +-{} {}", node.Scalar(), boundText(bound), unit));
  return v;
}

double YamlReader::positive(const YAML::Node& node, const std::string& path, const char* problem) const {
  const double v = number(node, path);
  if (!(v > 0)) fail(node, path, problem);
  return v;
}

double YamlReader::nonNegative(const YAML::Node& node, const std::string& path, const char* problem) const {
  const double v = number(node, path);
  if (v < 0) fail(node, path, problem);
  return v;
}

double YamlReader::inRange(const YAML::Node& node, const std::string& path, double lo, double hi,
                           const char* ends) const {
  const double v = number(node, path);
  const bool lo_open = ends[0] == '(', hi_open = ends[1] == ')';
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  if (!(above_lo && below_hi)) fail(node, path, fmt::format("must be in {}{}, {}{}", ends[0], lo, hi, ends[1]));
  return v;
}

int YamlReader::wholeNumber(const YAML::Node& node, const std::string& path, int lo, int hi) const {
  const double v = number(node, path);
  if (v != std::round(v) || v < lo || v > hi) fail(node, path, fmt::format("must be a whole number in {}..{}", lo, hi));
  return static_cast<int>(v);
}

int YamlReader::decimation(const YAML::Node& node, const std::string& path, double rate_hz, double step_s,
                           const std::string& problem) const {
  const double steps = 1.0 / (rate_hz * step_s);
  if (std::abs(steps - std::round(steps)) > 1e-6 || std::round(steps) < 1) fail(node, path, problem);
  return static_cast<int>(std::round(steps));
}

std::string YamlReader::text(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar() || node.Scalar().empty()) fail(node, path, "must be a non-empty string");
  return node.Scalar();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "must be true or false");
  const std::string v = node.Scalar();
  if (v == "true") return true;
  if (v == "false") return false;
  fail(node, path, "'" + v + "' is not true or false");
}

ContactPrimitive YamlReader::primitive(const YAML::Node& node, const std::string& path) const {
  const std::string v = text(node, path);
  if (const std::optional<ContactPrimitive> c = contactPrimitiveFromName(v)) return *c;
  fail(node, path, "'" + v + "' is not one of: " + kContactPrimitiveNames);
}

BodyRegion YamlReader::region(const YAML::Node& node, const std::string& path) const {
  const std::string v = text(node, path);
  if (const std::optional<BodyRegion> b = bodyRegionFromName(v)) return *b;
  fail(node, path, "unknown body region '" + v + "' (" + bodyRegionNames() + ")");
}

Vec3 YamlReader::vec3(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() != 3) fail(node, path, "must be a list of 3 numbers");
  return {number(node[0], path + "[0]"), number(node[1], path + "[1]"), number(node[2], path + "[2]")};
}

Vec3 YamlReader::vec3(const YAML::Node& node, const std::string& path, double bound, const char* unit) const {
  if (!node.IsSequence() || node.size() != 3) fail(node, path, "must be a list of 3 numbers");
  return {bounded(node[0], path + "[0]", bound, unit), bounded(node[1], path + "[1]", bound, unit),
          bounded(node[2], path + "[2]", bound, unit)};
}

Inertia YamlReader::inertial(const YAML::Node& node, const std::string& path) const {
  allowOnly(node, path, {"mass", "com", "inertia"});
  Inertia in;
  in.mass = finiteNumber(require(node, "mass", path), join(path, "mass"), false);
  if (in.mass > kMaxMass)
    fail(node["mass"], join(path, "mass"),
         fmt::format("{} is out of range: a mass must be at most {} kg", node["mass"].Scalar(), boundText(kMaxMass)));
  in.com = position(require(node, "com", path), join(path, "com"));
  const YAML::Node I = require(node, "inertia", path);
  const std::string ip = join(path, "inertia");
  if (!I.IsSequence() || I.size() != 6) fail(I, ip, "must be a list of 6 numbers [ixx, ixy, ixz, iyy, iyz, izz]");
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = bounded(I[i], fmt::format("{}[{}]", ip, i), kMaxInertia, "kg m^2");
  in.I_com << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  try {
    checkInertia(in, "");
  } catch (const Error& e) {
    fail(node, path, e.problem());
  }
  return in;
}

}  // namespace omniwbc::detail
