// A scenario file with a sweep section (docs/sweeps.md).
#include "omniwbc/io/sweep_study.hpp"

#include <cmath>
#include <filesystem>
#include <mutex>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "scenario_tree_reader.hpp"
#include "sweep_reader.hpp"
#include "yaml_reader.hpp"

namespace omniwbc {

struct SweepStudy::Impl {
  detail::YamlReader yaml;
  std::unique_ptr<detail::ScenarioTreeReader> reader;
  std::string text;  // the file: parsed again for each run (a clone would lose the line:col of its errors)
  SweepSpec spec;
  std::string name, fingerprint;
  Scenario nominal;
  mutable std::mutex mutex;  // the reader caches models; yaml-cpp trees are not shared across threads

  Impl(const std::string& source, const std::string& base_dir) : yaml(source) {
    reader = detail::makeScenarioTreeReader(yaml, base_dir);
  }

  /// The scenario with `values` (one per column) written into a copy of the tree.
  bool seed_swept = false;  // a parameter sets sensors.seed: the run's seed does not replace it

  Scenario build(const std::vector<double>& values, const std::string& label) const {
    YAML::Node tree = yaml.parse(text);
    tree.remove("sweep");
    const std::vector<std::vector<std::string>> paths = spec.paths();
    const std::vector<std::string> cols = spec.columns();
    for (std::size_t i = 0; i < paths.size(); ++i)
      for (const std::string& field : paths[i]) {
        const std::string problem = detail::setAtPath(tree, field, values[i]);
        if (!problem.empty())
          throw Error(yaml.source(), fmt::format("sweep.parameters.{}: the path '{}' {}", cols[i], field, problem));
      }
    try {
      return reader->read(tree, name, label);
    } catch (const Error& e) {
      std::string v;
      for (std::size_t i = 0; i < cols.size(); ++i) v += fmt::format("{}{} = {:.9g}", i ? ", " : "", cols[i], values[i]);
      throw Error(yaml.source(), fmt::format("{} ({}): {}", label, v, e.what()));
    }
  }
};

namespace {
std::string fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}
}  // namespace

SweepStudy::SweepStudy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SweepStudy::~SweepStudy() = default;
SweepStudy::SweepStudy(SweepStudy&&) noexcept = default;
SweepStudy& SweepStudy::operator=(SweepStudy&&) noexcept = default;

SweepStudy SweepStudy::load(const std::string& path) {
  return fromYaml(detail::readTextFile(path, "scenario file"), path, std::filesystem::path(path).parent_path().string());
}

SweepStudy SweepStudy::fromYaml(const std::string& text, const std::string& source_name, const std::string& base_dir) {
  auto impl = std::make_unique<Impl>(source_name, base_dir);
  const detail::YamlReader& r = impl->yaml;
  YAML::Node root = r.parse(text);
  r.requireMap(root, "");
  const YAML::Node sweep = root["sweep"];
  if (!sweep)
    throw Error(source_name, "has no sweep section (docs/sweeps.md): run it with omniwbc sim, or add sweep: {samples, parameters}");
  if (root["variants"]) r.fail(root["variants"], "variants", "a file with a sweep cannot list variants (give the sweep a values: list)");
  impl->spec = detail::readSweepSpec(r, sweep, base_dir);
  impl->name = std::filesystem::path(source_name).stem().string();
  if (root["name"]) impl->name = r.text(root["name"], "name");
  impl->text = text;
  impl->nominal = impl->reader->read(root, impl->name, "");
  // The fingerprint: the file, the robot file and every identification file it reads.
  std::string all = text;
  if (!impl->nominal.robot_path.empty()) all += detail::readTextFile(impl->nominal.robot_path, "robot file");
  for (const auto& kv : sweep["parameters"])
    if (kv.second.IsMap() && kv.second["identification"]) {
      const std::filesystem::path fp(kv.second["identification"].as<std::string>());
      all += detail::readTextFile(fp.is_absolute() ? fp.string() : (std::filesystem::path(base_dir) / fp).string(),
                                  "identification file");
    }
  impl->fingerprint = fnv1a(all);
  for (const std::vector<std::string>& column : impl->spec.paths())
    for (const std::string& f : column) impl->seed_swept = impl->seed_swept || f == "sensors.seed";
  // Run 0, and each parameter at its ends with the others as in run 0: a
  // study whose range the reader refuses fails here, not in the middle.
  const SweepRun first = drawRun(impl->spec, 0);
  impl->build(first.values, "run 0");
  std::size_t col = 0;
  using Kind = SweepDistribution::Kind;
  for (const SweepParameter& p : impl->spec.parameters) {
    const SweepDistribution& d = p.distribution;
    std::vector<double> ends;
    if (d.kind == Kind::Values) ends = d.values;
    if (d.kind == Kind::Uniform || d.kind == Kind::TruncatedNormal) ends = {d.low, d.high};
    if (d.kind == Kind::Normal) ends = {d.mean - 4 * d.stddev, d.mean + 4 * d.stddev};
    for (const double e : ends) {
      std::vector<double> v = first.values;
      v[col] = d.quantum > 0 ? std::round(e / d.quantum) * d.quantum : e;
      if (d.quantum > 0 && (d.kind == Kind::Uniform || d.kind == Kind::TruncatedNormal)) {
        if (v[col] > d.high) v[col] -= d.quantum;
        if (v[col] < d.low) v[col] += d.quantum;
      }
      impl->build(v, fmt::format("sweep.parameters.{} = {:.9g}", p.names.front(), v[col]));
    }
    col += static_cast<std::size_t>(d.width());
  }
  return SweepStudy(std::move(impl));
}

const SweepSpec& SweepStudy::spec() const { return impl_->spec; }
const std::string& SweepStudy::source() const { return impl_->yaml.source(); }
const std::string& SweepStudy::name() const { return impl_->name; }
const std::string& SweepStudy::fingerprint() const { return impl_->fingerprint; }
const Scenario& SweepStudy::nominal() const { return impl_->nominal; }

Scenario SweepStudy::scenarioFor(const SweepRun& run) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Scenario s = impl_->build(run.values, fmt::format("run {}", run.index));
  // Each draw its own sensor noise, fixed by the run's seed (32 bits of it), unless swept.
  if (!impl_->seed_swept) s.sensors.seed = static_cast<unsigned>((run.seed >> 32) ^ (run.seed & 0xffffffffULL));
  return s;
}

}  // namespace omniwbc
