#pragma once
// The robustness report of a sweep folder (docs/sweeps.md): success rate,
// the metrics' distributions, each metric against its most influential
// parameter (by rank correlation), the worst runs and how to replay them.
#include <ostream>
#include <string>
#include <vector>

namespace omniwbc::report {

struct SweepSummary {
  long runs = 0, successes = 0;
  double success_rate = 0, success_low = 0, success_high = 0;  ///< Wilson 95 % interval
  std::vector<std::pair<std::string, long>> ends;              ///< how runs ended, with counts
  struct Metric {
    std::string name;
    long count = 0;  ///< runs where it applies
    double min = 0, median = 0, p95 = 0, max = 0;
    std::string influence;  ///< the parameter with the largest |rank correlation| (none below 0.1)
    double rho = 0;
  };
  std::vector<Metric> metrics;
  struct Worst {
    long index = 0;
    std::string end, why;
    std::vector<std::pair<std::string, double>> values;
    std::string replay;  ///< the omniwbc sim command that replays it with a full report
  };
  std::vector<Worst> worst;
  std::vector<std::string> plots;  ///< relative to the folder
};

/// Reads DIR/runs.csv and DIR/sweep.json; writes robustness.json, the plots
/// (gnuplot, when `plots` and installed) and report.html. Throws omniwbc::Error
/// (a missing or malformed folder); a gnuplot failure leaves the report without
/// its plots and is described on `warnings` when given.
SweepSummary writeSweepReport(const std::string& dir, bool plots, std::ostream* warnings = nullptr);
void printSweepSummary(std::ostream& os, const SweepSummary& summary, const std::string& dir);

}  // namespace omniwbc::report
