#pragma once
// A scenario file with a sweep section (docs/sweeps.md): the study's
// parameters and, for any run index, the scenario that run simulates.
#include <memory>
#include <string>

#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/sim/sweep.hpp"

namespace omniwbc {

class SweepStudy {
 public:
  /// Reads a scenario file with a `sweep:` section; throws omniwbc::Error
  /// "file:line:col: field ...: problem" on anything malformed, and when the
  /// scenario of run 0 or of a parameter's end values is refused.
  static SweepStudy load(const std::string& path);
  static SweepStudy fromYaml(const std::string& text, const std::string& source_name, const std::string& base_dir);
  ~SweepStudy();
  SweepStudy(SweepStudy&&) noexcept;
  SweepStudy& operator=(SweepStudy&&) noexcept;

  const SweepSpec& spec() const;
  const std::string& source() const;
  /// The scenario's name (the file's stem or its name field).
  const std::string& name() const;
  /// 16 hex digits of a hash of the file's text: shards of one study carry the same.
  const std::string& fingerprint() const;
  /// The file's scenario without the sweep (every parameter as the file gives it).
  const Scenario& nominal() const;
  /// The scenario of one run: the file with each column's value written at its
  /// path, read like any scenario file, named "run <index>", with the sensor
  /// noise seeded by the run's seed. Thread-safe. Throws omniwbc::Error naming
  /// the run and its values when the reader refuses them.
  Scenario scenarioFor(const SweepRun& run) const;

 private:
  struct Impl;
  explicit SweepStudy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniwbc
