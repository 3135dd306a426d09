#pragma once
// PNG figures like the thesis' (error per axis, base velocities, base path,
// torques, the external force), drawn by gnuplot from the CSV logs.
#include <string>
#include <vector>

#include "omniwbc/io/run_files.hpp"

namespace omniwbc::report {

bool gnuplotAvailable();
/// Writes DIR/plots/plots.gp and renders it; returns the PNG paths relative to
/// DIR. Throws omniwbc::Error with gnuplot's message if it fails.
std::vector<std::string> renderPlots(const std::vector<RunRecord>& runs, const std::string& dir);

}  // namespace omniwbc::report
