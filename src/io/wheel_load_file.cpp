// Reader of the wheel-load experiment format (docs/identification.md).
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "yaml_reader.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/wheel_load_file.hpp"

namespace omniwbc {

namespace {
constexpr double kMaxWheelLoad = 1e5;  // kg per reading (docs/identification.md)
}  // namespace

WheelLoadExperiment parseWheelLoadExperiment(const std::string& text, const std::string& source) {
  detail::YamlReader rd(source);
  const YAML::Node root = rd.parse(text);
  rd.allowOnly(root, "",
               {"format", "contact_model", "wheels", "scale", "phases", "fixtures", "subtract", "monte_carlo"});
  if (rd.text(rd.require(root, "format", ""), "format") != "omniwbc-wheel-loads/1")
    rd.fail(root["format"], "format", "expected 'omniwbc-wheel-loads/1'");
  WheelLoadExperiment e;
  e.source = source;
  if (root["contact_model"])
    e.contact_model = rd.choice<WheelContactModel>(
        root["contact_model"], "contact_model",
        {{"round_wheel", WheelContactModel::RoundWheel}, {"fixed_contact", WheelContactModel::FixedContact}});
  const bool round = e.contact_model == WheelContactModel::RoundWheel;
  const YAML::Node wheels = rd.require(root, "wheels", "");
  rd.requireSequence(wheels, "wheels");
  std::map<std::string, int> wheel_index;
  bool every_radius = true;
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const std::string p = fmt::format("wheels[{}]", i);
    rd.allowOnly(wheels[i], p, {"name", "contact", "radius", "axle"});
    const std::string name = rd.text(rd.require(wheels[i], "name", p), p + ".name");
    if (!wheel_index.emplace(name, static_cast<int>(i)).second) rd.fail(wheels[i]["name"], p + ".name", "duplicate wheel");
    e.wheel_names.push_back(name);
    e.contacts.push_back(rd.vec3(rd.require(wheels[i], "contact", p), p + ".contact"));
    // The radius and axle are read (and checked) with either model; only the
    // round-wheel model uses them and needs the radius.
    if (wheels[i]["radius"])
      e.radii.push_back(rd.nonNegative(wheels[i]["radius"], p + ".radius", "must be >= 0"));
    else if (round)
      rd.fail(wheels[i], p + ".radius",
              "is missing (contact_model round_wheel, the default, needs each wheel's radius; "
              "contact_model: fixed_contact for contacts fixed in the chassis)");
    else
      every_radius = false;
    Eigen::Vector3d axle = Eigen::Vector3d::UnitY();
    if (wheels[i]["axle"]) {
      axle = rd.vec3(wheels[i]["axle"], p + ".axle");
      if (!(axle.norm() > 1e-12)) rd.fail(wheels[i]["axle"], p + ".axle", "must be a non-zero direction");
      if (!(axle.normalized().head<2>().norm() > 1e-6)) rd.fail(wheels[i]["axle"], p + ".axle", "must not be vertical");
    }
    e.axles.push_back(axle);
  }
  if (!every_radius) e.radii.clear();
  if (e.contacts.size() < 3) rd.fail(wheels, "wheels", "at least three wheels are needed");
  const YAML::Node scale = rd.require(root, "scale", "");
  rd.allowOnly(scale, "scale", {"resolution", "deviation"});
  e.scale_resolution = rd.nonNegative(rd.require(scale, "resolution", "scale"), "scale.resolution", "must be >= 0");
  e.scale_deviation = rd.nonNegative(rd.require(scale, "deviation", "scale"), "scale.deviation", "must be >= 0");

  const YAML::Node phases = rd.require(root, "phases", "");
  rd.requireSequence(phases, "phases");
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const std::string p = fmt::format("phases[{}]", k);
    const YAML::Node n = phases[k];
    rd.allowOnly(n, p, {"name", "tilt", "loads"});
    WheelLoadPhase ph;
    ph.name = rd.text(rd.require(n, "name", p), p + ".name");
    if (n["tilt"]) {
      const std::string tp = p + ".tilt";
      const YAML::Node t = n["tilt"];
      rd.allowOnly(t, tp, {"angle", "elevation", "span", "resolution", "raised"});
      const YAML::Node raised = rd.require(t, "raised", tp);
      rd.requireSequence(raised, tp + ".raised");
      for (std::size_t r = 0; r < raised.size(); ++r) {
        const std::string wn = rd.text(raised[r], fmt::format("{}.raised[{}]", tp, r));
        const auto it = wheel_index.find(wn);
        if (it == wheel_index.end()) rd.fail(raised[r], fmt::format("{}.raised[{}]", tp, r), "unknown wheel '" + wn + "'");
        ph.raised.push_back(it->second);
      }
      if (ph.raised.empty()) rd.fail(raised, tp + ".raised", "a tilted phase lifts at least one wheel");
      if (t["angle"]) {
        if (t["elevation"] || t["span"]) rd.fail(t, tp, "give either angle or elevation and span, not both");
        ph.tilt_angle = rd.number(t["angle"], tp + ".angle");
      } else {
        ph.elevation = rd.number(rd.require(t, "elevation", tp), tp + ".elevation");
        ph.span = rd.positive(rd.require(t, "span", tp), tp + ".span", "must be > 0");
        if (std::abs(ph.elevation) >= ph.span) rd.fail(t["elevation"], tp + ".elevation", "must be smaller than the span");
        ph.tilt_angle = std::asin(ph.elevation / ph.span);
        if (t["resolution"]) ph.elevation_resolution = rd.number(t["resolution"], tp + ".resolution");
      }
      if (!(std::abs(ph.tilt_angle) > 1e-9)) rd.fail(t, tp, "a tilted phase with zero tilt (omit 'tilt' for a level phase)");
    }
    const YAML::Node loads = rd.require(n, "loads", p);
    rd.requireMap(loads, p + ".loads");
    ph.readings.assign(e.contacts.size(), {});
    for (const auto& kv : loads) {
      const std::string wn = kv.first.as<std::string>();
      const std::string lp = p + ".loads." + wn;
      const auto it = wheel_index.find(wn);
      if (it == wheel_index.end()) rd.fail(kv.first, lp, "unknown wheel '" + wn + "'");
      rd.requireSequence(kv.second, lp);
      if (kv.second.size() == 0) rd.fail(kv.second, lp, "needs at least one reading");
      for (std::size_t r = 0; r < kv.second.size(); ++r) {
        const std::string rp = fmt::format("{}[{}]", lp, r);
        const double v = rd.nonNegative(kv.second[r], rp, "negative load");
        if (v > kMaxWheelLoad) rd.fail(kv.second[r], rp, "over 100,000 kg on one wheel: beyond any wheel scale (kg)");
        ph.readings[static_cast<std::size_t>(it->second)].push_back(v);
      }
    }
    for (std::size_t w = 0; w < e.contacts.size(); ++w)
      if (ph.readings[w].empty()) rd.fail(loads, p + ".loads." + e.wheel_names[w], "is missing (a load for every wheel)");
    int loaded = 0;
    for (const auto& r : ph.readings) {
      double s = 0;
      for (double v : r) s += v;
      loaded += s > 0;
    }
    if (loaded < 3) rd.fail(loads, p + ".loads", "fewer than three wheels carry load");
    e.phases.push_back(ph);
  }
  std::map<std::string, Fixture> fixtures;
  if (root["fixtures"]) {
    rd.requireSequence(root["fixtures"], "fixtures");
    for (std::size_t i = 0; i < root["fixtures"].size(); ++i) {
      const std::string p = fmt::format("fixtures[{}]", i);
      const YAML::Node f = root["fixtures"][i];
      rd.allowOnly(f, p, {"name", "mass", "com"});
      Fixture fx;
      fx.name = rd.text(rd.require(f, "name", p), p + ".name");
      fx.mass = rd.nonNegative(rd.require(f, "mass", p), p + ".mass", "negative mass");
      if (f["com"]) fx.com = rd.vec3(f["com"], p + ".com");
      fixtures[fx.name] = fx;
    }
  }
  if (root["subtract"]) {
    rd.requireSequence(root["subtract"], "subtract");
    for (std::size_t i = 0; i < root["subtract"].size(); ++i) {
      const std::string p = fmt::format("subtract[{}]", i);
      const std::string name = rd.text(root["subtract"][i], p);
      const auto it = fixtures.find(name);
      if (it == fixtures.end()) rd.fail(root["subtract"][i], p, "unknown fixture '" + name + "'");
      e.subtract.push_back(it->second);
    }
  }
  if (root["monte_carlo"]) {
    const YAML::Node mc = root["monte_carlo"];
    rd.allowOnly(mc, "monte_carlo", {"samples", "seed"});
    e.mc_samples = static_cast<int>(rd.number(rd.require(mc, "samples", "monte_carlo"), "monte_carlo.samples"));
    e.mc_seed = static_cast<std::uint64_t>(rd.number(rd.require(mc, "seed", "monte_carlo"), "monte_carlo.seed"));
    if (e.mc_samples < 100) rd.fail(mc["samples"], "monte_carlo.samples", "must be >= 100");
  }
  bool level = false;
  for (const auto& ph : e.phases) level = level || ph.raised.empty();
  if (!level) rd.fail(phases, "phases", "a level phase (without 'tilt') is needed");
  return e;
}

WheelLoadExperiment loadWheelLoadExperiment(const std::string& path) {
  return parseWheelLoadExperiment(detail::readTextFile(path, "wheel-load file"), path);
}

}  // namespace omniwbc
