#pragma once
// Strict YAML field access with error messages "file:line:col: field 'a.b[2].c': problem".
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "omniwbc/model/model.hpp"
#include "omniwbc/spatial/inertia.hpp"

namespace omniwbc::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& problem) const;
  /// Parses YAML text; a syntax error becomes "source:line:col: YAML syntax: ...".
  YAML::Node parse(const std::string& text) const;
  /// A child that must exist.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& path) const;
  /// Fails on any key of the map that is not listed (catches typos).
  void allowOnly(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> keys) const;
  void allowOnly(const YAML::Node& map, const std::string& path, const std::vector<const char*>& keys) const;
  void requireMap(const YAML::Node& node, const std::string& path) const;
  void requireSequence(const YAML::Node& node, const std::string& path) const;

  /// The ranges every reader shares (docs/robot-format.md, "Ranges").
  static constexpr double kMaxNumber = 1e9;    ///< any number read (limits may also be .inf)
  static constexpr double kMaxLength = 1e3;    ///< m: positions, offsets, sizes, heights, radii
  static constexpr double kMaxAngle = 1e3;     ///< rad: DH angles, rpy, roller angles
  static constexpr double kMaxMass = 1e6;      ///< kg
  static constexpr double kMaxInertia = 1e6;   ///< kg m^2, each entry
  static constexpr double kMaxGravity = 1e3;   ///< m/s^2, each component

  /// A number: a literal, .inf, or a simple expression of pi such as -pi/2 or 0.5*pi;
  /// finite (or +-inf if allowed) and within +-kMaxNumber.
  double number(const YAML::Node& node, const std::string& path, bool allow_inf = false) const;
  /// A number within +-bound, the message naming the unit: "must be within +-1000 m".
  double bounded(const YAML::Node& node, const std::string& path, double bound, const char* unit) const;
  /// A length in metres within +-kMaxLength.
  double length(const YAML::Node& node, const std::string& path) const {
    return bounded(node, path, kMaxLength, "m");
  }
  /// An angle in radians within +-kMaxAngle.
  double angle(const YAML::Node& node, const std::string& path) const {
    return bounded(node, path, kMaxAngle, "rad");
  }
  /// A number > 0; `problem` is the message otherwise.
  double positive(const YAML::Node& node, const std::string& path, const char* problem = "must be positive") const;
  /// A number >= 0; `problem` is the message otherwise.
  double nonNegative(const YAML::Node& node, const std::string& path,
                     const char* problem = "must not be negative") const;
  /// A number in the interval from lo to hi; `ends` gives its brackets, "[]", "(]", "[)" or "()" (open ends
  /// excluded), and the message "must be in (lo, hi]".
  double inRange(const YAML::Node& node, const std::string& path, double lo, double hi, const char* ends = "[]") const;
  /// A whole number in lo..hi (written as a number: 12 or 12.0).
  int wholeNumber(const YAML::Node& node, const std::string& path, int lo, int hi) const;
  /// How many steps of `step_s` seconds make one period of `rate_hz`: the rate must
  /// divide 1 / step_s into a whole number (>= 1) of steps, else `problem` is the
  /// message at `node` (which may be absent: the rate is then a default).
  int decimation(const YAML::Node& node, const std::string& path, double rate_hz, double step_s,
                 const std::string& problem) const;
  /// One of named values, e.g. choice<Bodies>(n, p, {{"base", Bodies::Base}, {"arm", Bodies::Arm}});
  /// otherwise "'x' is not one of: base, arm".
  template <class E>
  E choice(const YAML::Node& node, const std::string& path,
           std::initializer_list<std::pair<const char*, E>> options) const {
    const std::string v = text(node, path);
    std::string list;
    for (const auto& [key, value] : options) {
      if (v == key) return value;
      list += list.empty() ? key : std::string(", ") + key;
    }
    fail(node, path, "'" + v + "' is not one of: " + list);
  }
  std::string text(const YAML::Node& node, const std::string& path) const;
  /// true or false, nothing else.
  bool boolean(const YAML::Node& node, const std::string& path) const;
  /// any, sphere, edge, wedge or flat.
  ContactPrimitive primitive(const YAML::Node& node, const std::string& path) const;
  /// An ISO/TS 15066 body region by its file name ("chest", "upper_arm", ...).
  BodyRegion region(const YAML::Node& node, const std::string& path) const;
  Vec3 vec3(const YAML::Node& node, const std::string& path) const;
  /// Three numbers, each within +-bound (unit for the message).
  Vec3 vec3(const YAML::Node& node, const std::string& path, double bound, const char* unit) const;
  /// Three lengths in metres (a position), each within +-kMaxLength.
  Vec3 position(const YAML::Node& node, const std::string& path) const { return vec3(node, path, kMaxLength, "m"); }
  /// {mass, com [3], inertia [ixx, ixy, ixz, iyy, iyz, izz]}, validated: mass in [0, kMaxMass],
  /// com a position, each inertia entry within +-kMaxInertia, physically valid (checkInertia).
  Inertia inertial(const YAML::Node& node, const std::string& path) const;

  /// "1e9" for 1e9, "1000" for 1000.
  static std::string boundText(double bound);

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const std::string& source() const { return source_; }

 private:
  /// A number, finite (or +-inf if allowed), without a bound on its magnitude.
  double finiteNumber(const YAML::Node& node, const std::string& path, bool allow_inf) const;

  std::string source_;
};

/// The whole content of a file; Error "path: cannot open <what>" otherwise.
std::string readTextFile(const std::string& path, const std::string& what);

/// A list of points of interest (docs/safety.md), each on a frame of the model:
/// {name, frame, point, direction | along_motion, primitive, size, region}.
std::vector<PointOfInterest> readPointsOfInterest(const YamlReader& r, const YAML::Node& list, const std::string& path,
                                                  const Model& model);

}  // namespace omniwbc::detail
