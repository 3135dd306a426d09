#pragma once
// Runs the variants of a shipped scenario file through the library (what
// `omniwbc sim` does, without the files) and keeps the metrics by label.
#include <map>
#include <memory>
#include <string>

#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/test_robots.hpp"

namespace omniwbc::test {

struct VariantRun {
  std::unique_ptr<Simulator> sim;
  SimResult result;
  SimMetrics metrics;
};

inline std::map<std::string, VariantRun> runScenarioFile(const std::string& relative_path) {
  std::map<std::string, VariantRun> out;
  for (const Scenario& s : loadScenarios(sourcePath(relative_path))) {
    VariantRun r;
    r.sim = std::make_unique<Simulator>(s);
    r.result = r.sim->run();
    r.metrics = computeMetrics(*r.sim, r.result);
    out.emplace(s.label(), std::move(r));
  }
  return out;
}

/// Largest |error component i| (0..5 = x, y, z, rx, ry, rz in D) over the run.
inline double maxAbsError(const VariantRun& r, int i) {
  const SimLog& log = r.sim->log();
  double m = 0;
  for (int row = 0; row < log.rows(); ++row) m = std::max(m, std::abs(log.at(row, log.error, i)));
  return m;
}

}  // namespace omniwbc::test
