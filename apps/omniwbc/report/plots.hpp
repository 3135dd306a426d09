#pragma once
// PNG figures like the thesis' (error per axis, base velocities, base path,
// torques, the external force), drawn by gnuplot from the CSV logs.
#include <filesystem>
#include <string>
#include <vector>

#include "omniwbc/io/run_files.hpp"

namespace omniwbc::report {

bool gnuplotAvailable();
/// Writes DIR/plots/plots.gp and renders it; returns the PNG paths relative to
/// DIR. Throws WriteError saying why if a figure could not be drawn whole.
std::vector<std::string> renderPlots(const std::vector<RunRecord>& runs, const std::string& dir);

/// Writes `script` to DIR/script_name and runs gnuplot on it in DIR; the script
/// draws each of `outputs` (relative to DIR) as "<output>.tmp". Each is checked
/// to be a whole PNG and renamed into place; otherwise every .tmp is removed
/// and WriteError names the figure and the cause (a full disk, gnuplot's messages).
void drawWithGnuplot(const std::filesystem::path& dir, const std::string& script_name, const std::string& script,
                     const std::vector<std::string>& outputs);

}  // namespace omniwbc::report
