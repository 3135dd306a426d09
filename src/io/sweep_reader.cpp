// The sweep section of a scenario file (docs/sweeps.md).
#include "sweep_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "omniwbc/io/wheel_load_file.hpp"

namespace omniwbc::detail {
namespace {

constexpr long kMaxRuns = 10'000'000;

struct PathToken {
  std::string key;  // "" for an index
  long index = -1;
};

/// "a.b[2].c" -> a, b, [2], c; empty on a malformed path.
std::vector<PathToken> tokens(const std::string& path) {
  std::vector<PathToken> out;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t j = path.find(']', i);
      if (j == std::string::npos || j == i + 1) return {};
      const std::string digits = path.substr(i + 1, j - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6) return {};
      out.push_back({"", std::stol(digits)});
      i = j + 1;
      if (i < path.size() && path[i] != '.' && path[i] != '[') return {};  // "a[0]b"
      if (i < path.size() && path[i] == '.') {
        if (++i == path.size()) return {};
      }
    } else {
      const std::size_t j = path.find_first_of(".[", i);
      const std::string key = path.substr(i, j == std::string::npos ? std::string::npos : j - i);
      if (key.empty() || key.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
                              std::string::npos)
        return {};
      out.push_back({key, -1});
      if (j == std::string::npos) break;
      i = path[j] == '.' ? j + 1 : j;
      if (path[j] == '.' && i == path.size()) return {};
    }
  }
  return out;
}

/// The path written one way: "a.b[2]" for "a.b[02]" (tokens() checked it).
std::string canonical(const std::vector<PathToken>& t) {
  std::string s;
  for (const PathToken& k : t) s += k.index < 0 ? (s.empty() ? "" : ".") + k.key : fmt::format("[{}]", k.index);
  return s;
}

SweepDistribution readDistribution(const YamlReader& r, const YAML::Node& n, const std::string& path,
                                   const std::string& base_dir, SweepParameter& p) {
  using Kind = SweepDistribution::Kind;
  SweepDistribution d;
  int given = 0;
  for (const char* k : {"value", "values", "uniform", "normal", "truncated_normal", "identification"})
    if (n[k]) ++given;
  if (given != 1)
    r.fail(n, path,
           "needs exactly one of: value, values, uniform, normal, truncated_normal, identification");
  if (n["value"]) {
    d.kind = Kind::Fixed;
    d.value = r.number(n["value"], path + ".value");
  } else if (const YAML::Node v = n["values"]) {
    d.kind = Kind::Values;
    r.requireSequence(v, path + ".values");
    if (v.size() == 0) r.fail(v, path + ".values", "must list at least one value");
    for (std::size_t i = 0; i < v.size(); ++i) d.values.push_back(r.number(v[i], fmt::format("{}.values[{}]", path, i)));
  } else if (const YAML::Node u = n["uniform"]) {
    d.kind = Kind::Uniform;
    if (!u.IsSequence() || u.size() != 2) r.fail(u, path + ".uniform", "must be [low, high]");
    d.low = r.number(u[0], path + ".uniform[0]");
    d.high = r.number(u[1], path + ".uniform[1]");
    if (!(d.low < d.high)) r.fail(u, path + ".uniform", "needs low < high");
  } else if (const YAML::Node g = n["normal"]) {
    d.kind = Kind::Normal;
    r.allowOnly(g, path + ".normal", {"mean", "std"});
    d.mean = r.number(r.require(g, "mean", path + ".normal"), path + ".normal.mean");
    d.stddev = r.positive(r.require(g, "std", path + ".normal"), path + ".normal.std");
  } else if (const YAML::Node t = n["truncated_normal"]) {
    d.kind = Kind::TruncatedNormal;
    const std::string tp = path + ".truncated_normal";
    r.allowOnly(t, tp, {"mean", "std", "min", "max"});
    d.mean = r.number(r.require(t, "mean", tp), tp + ".mean");
    d.stddev = r.positive(r.require(t, "std", tp), tp + ".std");
    d.low = r.number(r.require(t, "min", tp), tp + ".min");
    d.high = r.number(r.require(t, "max", tp), tp + ".max");
    if (!(d.low < d.high)) r.fail(t, tp, "needs min < max");
    // A window the normal almost never reaches is a mistake, not a distribution.
    const double pa = 0.5 * std::erfc(-(d.low - d.mean) / (d.stddev * std::sqrt(2.0)));
    const double pb = 0.5 * std::erfc(-(d.high - d.mean) / (d.stddev * std::sqrt(2.0)));
    if (!(pb - pa > 1e-9)) r.fail(t, tp, "[min, max] holds less than 1e-9 of the normal's probability");
  } else {
    // A joint normal of (mass, com) deviations with an identification's covariance.
    const YAML::Node idn = n["identification"];
    d.kind = Kind::JointNormal;
    const std::string file = r.text(idn, path + ".identification");
    const std::filesystem::path fp(file);
    const std::string full = fp.is_absolute() ? file : (std::filesystem::path(base_dir) / fp).lexically_normal().string();
    std::string method = "gum";
    if (n["method"]) method = r.choice<std::string>(n["method"], path + ".method", {{"gum", "gum"}, {"monte_carlo", "monte_carlo"}});
    ComResult res;
    try {
      res = identifyCom(loadWheelLoadExperiment(full));
    } catch (const Error& e) {
      r.fail(idn, path + ".identification", e.what());
    }
    Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
    for (const ComUncertainty& u : res.uncertainty)
      if (u.method == method) cov = u.covariance;
    double scale = 1.0;  // the covariance multiplied by scale^2 (e.g. 2 for a pessimistic study)
    if (n["scale"]) scale = r.positive(n["scale"], path + ".scale");
    Eigen::LLT<Eigen::Matrix4d> llt(scale * scale * cov);
    if (llt.info() != Eigen::Success || !(cov.diagonal().minCoeff() > 0))
      r.fail(idn, path + ".identification", "the identification's covariance is not positive definite");
    d.joint_mean = Eigen::Vector4d::Zero();
    d.joint_chol = llt.matrixL();
    const std::string name = p.names.front();
    if (p.paths.size() == 1 && p.paths.front().size() != 1)
      r.fail(n["path"], path + ".path", "an identification sets one field (plant.chassis_error by default)");
    const std::string target = p.paths.empty() ? "plant.chassis_error" : p.paths.front().front();
    p.names = {name + ".mass", name + ".com_x", name + ".com_y", name + ".com_z"};
    p.paths = {{target + ".mass"}, {target + ".com[0]"}, {target + ".com[1]"}, {target + ".com[2]"}};
  }
  if (n["quantum"]) {
    if (d.kind == Kind::Fixed || d.kind == Kind::Values || d.kind == Kind::JointNormal)
      r.fail(n["quantum"], path + ".quantum", "goes with uniform, normal or truncated_normal");
    d.quantum = r.positive(n["quantum"], path + ".quantum");
    if ((d.kind == Kind::Uniform || d.kind == Kind::TruncatedNormal) && quantumLow(d) > quantumHigh(d))
      r.fail(n["quantum"], path + ".quantum", fmt::format("no multiple of {} lies in [{}, {}]", d.quantum, d.low, d.high));
  }
  return d;
}

}  // namespace

std::string setAtPath(YAML::Node root, const std::string& path, double value) {
  const std::vector<PathToken> t = tokens(path);
  if (t.empty() || t.front().index >= 0) return "is not a path like controller.stiffness[0]";
  YAML::Node cur = root;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool last = i + 1 == t.size();
    YAML::Node next;
    if (t[i].index < 0) {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
        return fmt::format("'{}' is not a map in the file", t[i].key);
      next.reset(cur[t[i].key]);
    } else {
      if (!cur.IsDefined() || cur.IsNull()) cur = YAML::Node(YAML::NodeType::Sequence);
      if (!cur.IsSequence()) return fmt::format("the part before [{}] is not a list in the file", t[i].index);
      const long size = static_cast<long>(cur.size());
      if (t[i].index > size) return fmt::format("index [{}] is past the end of a list of {}", t[i].index, size);
      if (t[i].index == size) cur.push_back(0.0);
      next.reset(cur[static_cast<std::size_t>(t[i].index)]);
    }
    if (last) {
      if (next.IsDefined() && (next.IsMap() || next.IsSequence()))
        return "names a map or a list in the file, not a number";
      next = fmt::format("{:.17g}", value);
      return "";
    }
    cur.reset(next);
  }
  return "";
}

SweepSpec readSweepSpec(const YamlReader& r, const YAML::Node& n, const std::string& base_dir) {
  r.requireMap(n, "sweep");
  r.allowOnly(n, "sweep", {"samples", "seed", "tolerance", "parameters", "engine"});
  SweepSpec spec;
  if (n["engine"])
    spec.engine = r.choice<std::string>(n["engine"], "sweep.engine", {{"builtin", "builtin"}, {"mujoco", "mujoco"}});
  if (n["samples"]) spec.samples = r.wholeNumber(n["samples"], "sweep.samples", 1, static_cast<int>(kMaxRuns));
  if (n["seed"]) spec.seed = static_cast<std::uint64_t>(r.wholeNumber(n["seed"], "sweep.seed", 0, 1'000'000'000));
  if (const YAML::Node t = n["tolerance"]) {
    r.allowOnly(t, "sweep.tolerance", {"final_position", "final_orientation", "safety_violation_steps"});
    if (t["final_position"]) spec.tolerance.final_position_m = r.positive(t["final_position"], "sweep.tolerance.final_position");
    if (t["final_orientation"])
      spec.tolerance.final_orientation_rad = r.positive(t["final_orientation"], "sweep.tolerance.final_orientation");
    if (t["safety_violation_steps"])
      spec.tolerance.safety_violation_steps =
          r.wholeNumber(t["safety_violation_steps"], "sweep.tolerance.safety_violation_steps", 0, 2'000'000'000);
  }
  const YAML::Node ps = r.require(n, "parameters", "sweep");
  r.requireMap(ps, "sweep.parameters");
  if (ps.size() == 0) r.fail(ps, "sweep.parameters", "must name at least one parameter");
  for (const auto& kv : ps) {
    const std::string name = kv.first.as<std::string>();
    const std::string path = "sweep.parameters." + name;
    if (name.empty() || name.find_first_of(",\"'\n\r") != std::string::npos)
      r.fail(kv.second, path, "a parameter's name must not be empty or hold commas, quotes or line breaks");
    const YAML::Node& p = kv.second;
    r.requireMap(p, path);
    r.allowOnly(p, path, {"path", "value", "values", "uniform", "normal", "truncated_normal", "identification",
                          "method", "scale", "quantum"});
    SweepParameter param;
    param.names = {name};
    if (const YAML::Node pp = p["path"]) {  // one field, or a list of fields that take the same value
      std::vector<std::string> fields;
      if (pp.IsSequence()) {
        if (pp.size() == 0) r.fail(pp, path + ".path", "must name at least one field");
        for (std::size_t i = 0; i < pp.size(); ++i) fields.push_back(r.text(pp[i], fmt::format("{}.path[{}]", path, i)));
      } else {
        fields.push_back(r.text(pp, path + ".path"));
      }
      param.paths = {fields};
    }
    else if (!p["identification"]) r.fail(p, path, "needs a path (the field it sets, e.g. controller.stiffness[0])");
    if ((p["method"] || p["scale"]) && !p["identification"]) r.fail(p, path, "method and scale go with identification");
    param.distribution = readDistribution(r, p, path, base_dir, param);
    for (std::vector<std::string>& column : param.paths)
      for (std::string& target : column) {
        const std::vector<PathToken> t = tokens(target);
        if (t.empty() || t.front().index >= 0)
          r.fail(p["path"] ? p["path"] : p, path + ".path", "'" + target + "' is not a path like controller.stiffness[0]");
        if (t.front().key == "sweep" || t.front().key == "variants" || t.front().key == "name")
          r.fail(p["path"] ? p["path"] : p, path + ".path", "'" + target + "': a sweep sets fields of the scenario, not of '" + t.front().key + "'");
        target = canonical(t);
      }
    spec.parameters.push_back(std::move(param));
  }
  // The columns must be unique and every field set once.
  const std::vector<std::string> cols = spec.columns();
  for (std::size_t i = 0; i < cols.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (cols[i] == cols[j]) r.fail(ps, "sweep.parameters", "the column '" + cols[i] + "' is used twice");
  std::vector<std::string> fields;
  for (const std::vector<std::string>& column : spec.paths())
    for (const std::string& f : column) {
      if (std::find(fields.begin(), fields.end(), f) != fields.end())
        r.fail(ps, "sweep.parameters", "the field '" + f + "' is set twice");
      fields.push_back(f);
    }
  const double runs = static_cast<double>(spec.samples) * static_cast<double>(spec.gridSize());
  if (runs > static_cast<double>(kMaxRuns))
    r.fail(n, "sweep", fmt::format("{:.0f} runs (grid {} x samples {}), more than the limit of 1e7", runs, spec.gridSize(),
                                   spec.samples));
  return spec;
}

}  // namespace omniwbc::detail
