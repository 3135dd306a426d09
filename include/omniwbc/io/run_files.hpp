#pragma once
// Files of one `omniwbc sim` run: the CSV log, metrics.json. Each file is
// written under a temporary name and renamed when complete, so a file with
// its final name is never a partial one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "omniwbc/core/error.hpp"
#include "omniwbc/sim/metrics.hpp"

namespace omniwbc::report {

/// One simulated variant with its outcome.
struct RunRecord {
  const Simulator* sim = nullptr;
  SimResult result;
  SimMetrics metrics;
  std::string file_stem;  ///< label made safe for file names
  std::string label;      ///< the variant, and the engine when a report has two: "K=500 [mujoco]"
  std::string engine;     ///< "builtin" or "mujoco"
  std::vector<std::string> frames;  ///< MuJoCo scene pictures, relative to the report folder
  std::string video;      ///< the same as a video ("" if none)
};

/// A file of a run could not be written: the disk is full, an I/O error, a
/// folder that cannot be written, a tool that draws it failed. The message
/// names the file and the system's reason.
class WriteError : public Error {
 public:
  using Error::Error;
};

/// Writes `text` to `path` through `path.tmp` + rename. On failure the
/// temporary file is removed and `path` is untouched; throws WriteError.
/// (Atomic against the tool failing, not against a power loss: no fsync.)
void writeFileAtomically(const std::string& path, const std::string& text);
/// "K=50 N/m" -> "K_50_N_m".
std::string fileStem(const std::string& label);
nlohmann::json metricsJson(const RunRecord& run);
/// {scenario, description, engine, variants: {label: metrics}}; each variant names its engine.
nlohmann::json scenarioJson(const std::vector<RunRecord>& runs);

}  // namespace omniwbc::report
