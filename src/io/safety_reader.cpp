#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/safety_files.hpp"
#include "safety_reader.hpp"

namespace omniwbc {
namespace detail {

SafetySetup readSafetySetup(const YamlReader& r, const YAML::Node& n, const std::string& path, const Model& model,
                            const std::string& base_dir, std::initializer_list<const char*> extra) {
  std::vector<const char*> keys{"points_of_interest", "curves", "transient_factor", "distance_threshold",
                                "hysteresis", "approach_speed", "max_rate_change", "reference_frame", "speed_margin",
                                "still_speed", "measured_rate_floor", "measured_speed", "stop_ratio",
                                "release_ratio"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  r.allowOnly(n, path, keys);
  SafetySetup s;
  const YAML::Node pois = n["points_of_interest"];
  if (!pois || (pois.IsScalar() && pois.Scalar() == "robot")) {
    s.pois = model.points_of_interest;
    if (s.pois.empty())
      r.fail(pois ? pois : n, YamlReader::join(path, "points_of_interest"), "the robot file declares no points of interest");
  } else {
    s.pois = readPointsOfInterest(r, pois, YamlReader::join(path, "points_of_interest"), model);
  }
  const std::string factor_path = YamlReader::join(path, "transient_factor");
  const double factor = n["transient_factor"] ? r.inRange(n["transient_factor"], factor_path, 1, 2, "[]") : 1.0;
  const std::string curves = n["curves"] ? r.text(n["curves"], YamlReader::join(path, "curves")) : "iso";
  if (curves == "iso") {
    s.curves = isoTs15066Curves(factor);
  } else {
    const std::filesystem::path p(curves);
    try {
      s.curves = loadSafetyCurves(p.is_absolute() ? curves : (std::filesystem::path(base_dir) / p).string());
    } catch (const Error& e) {
      r.fail(n["curves"], YamlReader::join(path, "curves"), e.what());
    }
  }
  auto nonneg = [&](const char* key, double& out) {
    if (n[key]) out = r.nonNegative(n[key], YamlReader::join(path, key));
  };
  nonneg("distance_threshold", s.config.distance_threshold);
  nonneg("hysteresis", s.config.hysteresis);
  nonneg("approach_speed", s.config.approach_speed);
  // A rate change of 0 would make the look-ahead (approach_speed / max_rate_change) infinite.
  if (n["max_rate_change"])
    s.config.max_rate_change = r.positive(n["max_rate_change"], YamlReader::join(path, "max_rate_change"),
                                          "must be > 0 (the look-ahead is approach_speed / max_rate_change)");
  if (n["speed_margin"])
    s.config.speed_margin = r.inRange(n["speed_margin"], YamlReader::join(path, "speed_margin"), 0, 1, "(]");
  if (n["still_speed"]) s.config.still_speed = r.positive(n["still_speed"], YamlReader::join(path, "still_speed"));
  if (n["measured_rate_floor"])
    s.config.measured_rate_floor =
        r.inRange(n["measured_rate_floor"], YamlReader::join(path, "measured_rate_floor"), 0, 1, "(]");
  if (n["measured_speed"]) s.config.use_measured = r.boolean(n["measured_speed"], YamlReader::join(path, "measured_speed"));
  if (n["stop_ratio"]) s.config.stop_ratio = r.positive(n["stop_ratio"], YamlReader::join(path, "stop_ratio"));
  if (n["release_ratio"]) s.config.release_ratio = r.positive(n["release_ratio"], YamlReader::join(path, "release_ratio"));
  if (n["reference_frame"]) {
    const std::string f = r.text(n["reference_frame"], YamlReader::join(path, "reference_frame"));
    s.config.reference_frame = model.frameId(f);
    if (s.config.reference_frame < 0)
      r.fail(n["reference_frame"], YamlReader::join(path, "reference_frame"), "unknown frame '" + f + "'");
  }
  for (const PointOfInterest& p : s.pois)
    if (!s.curves.find(p.primitive, p.region))
      r.fail(n, YamlReader::join(path, "curves"),
             fmt::format("no curve for point of interest '{}' (primitive '{}', region '{}')", p.name,
                         toString(p.primitive), toString(p.region)));
  return s;
}

}  // namespace detail

SafetyCheck loadSafetyCheckYaml(const std::string& text, const std::string& source, const std::string& base_dir) {
  const detail::YamlReader r(source);
  const YAML::Node root = r.parse(text);
  r.requireMap(root, "");
  SafetyCheck c;
  const std::string robot = root["robot"] ? r.text(root["robot"], "robot") : "default";
  try {
    if (robot == "default") c.model = shareModel(loadDefaultRobot());
    else {
      const std::filesystem::path p(robot);
      c.model = shareModel(loadRobot(p.is_absolute() ? robot : (std::filesystem::path(base_dir) / p).string()));
    }
  } catch (const Error& e) {
    r.fail(root["robot"], "robot", e.what());
  }
  const Model& model = *c.model;
  c.setup = detail::readSafetySetup(r, root, "", model, base_dir, {"robot", "q", "twist", "moving", "humans", "base_rates", "qd", "time_rate"});
  const YAML::Node q = r.require(root, "q", "");
  if (!q.IsSequence() || static_cast<int>(q.size()) != model.nv)
    r.fail(q, "q", fmt::format("must be a list of {} numbers", model.nv));
  c.request.q.resize(model.nv);
  for (int i = 0; i < model.nv; ++i) c.request.q[i] = r.number(q[i], fmt::format("q[{}]", i));
  const YAML::Node t = r.require(root, "twist", "");
  if (!t.IsSequence() || t.size() != 6) r.fail(t, "twist", "must be [vx, vy, vz, wx, wy, wz] in S");
  for (int i = 0; i < 6; ++i) c.request.twist[i] = r.number(t[i], fmt::format("twist[{}]", i));
  const std::string moving = root["moving"] ? r.text(root["moving"], "moving") : "both";
  if (const std::optional<Bodies> b = movingBodiesFromName(moving))
    c.request.moving = *b;
  else
    r.fail(root["moving"], "moving", fmt::format("'{}' is not one of: {}", moving, kMovingBodiesNames));
  if (const YAML::Node b = root["base_rates"]) {
    if (c.request.moving != Bodies::Whole) r.fail(b, "base_rates", "only for moving: both (the base rates of a whole-body motion)");
    c.request.base_rates = r.vec3(b, "base_rates");
  }
  if (const YAML::Node qd = root["qd"]) {
    if (!qd.IsSequence() || static_cast<int>(qd.size()) != model.nv)
      r.fail(qd, "qd", fmt::format("must be a list of {} numbers (the measured joint rates)", model.nv));
    c.request.measured_rates.resize(model.nv);
    for (int i = 0; i < model.nv; ++i) c.request.measured_rates[i] = r.number(qd[i], fmt::format("qd[{}]", i));
  }
  if (const YAML::Node tr = root["time_rate"]) c.request.time_rate = r.inRange(tr, "time_rate", 0, 1, "[]");
  // Required: a request without it (e.g. a truncated file) must not read as "nobody
  // near"; `humans: []` says so explicitly.
  if (!root["humans"] || root["humans"].IsNull())
    r.fail(root, "humans", "is missing (the people's positions, [[x, y, z], ...]; write humans: [] for nobody)");
  if (const YAML::Node h = root["humans"]) {
    r.requireSequence(h, "humans");
    c.request.humans.resize(3, static_cast<Eigen::Index>(h.size()));
    for (std::size_t i = 0; i < h.size(); ++i) c.request.humans.col(static_cast<Eigen::Index>(i)) = r.vec3(h[i], fmt::format("humans[{}]", i));
  }
  return c;
}

SafetyCheck loadSafetyCheck(const std::string& path) {
  return loadSafetyCheckYaml(detail::readTextFile(path, "safety request file"), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace omniwbc
