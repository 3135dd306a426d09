#pragma once
// report.html: the metrics, the plots and a 3D replay of the robot (base,
// wheels, arm links, task frame, set point, pushes) drawn on a canvas by
// plain JavaScript inside the page, so it works offline (docs/simulator.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "omniwbc/io/run_files.hpp"

namespace omniwbc::report {

/// Frames of the replay for one run: body origins in S at animation_fps.
nlohmann::json animationJson(const RunRecord& run);
std::string reportHtml(const std::vector<RunRecord>& runs, const std::vector<std::string>& plots);

}  // namespace omniwbc::report
