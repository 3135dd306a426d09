#pragma once
// Subcommands of the omniwbc tool; each registers itself on the CLI11 app.
#include <CLI/CLI.hpp>

namespace omniwbc::cli {

void addKinCommand(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addSimCommand(CLI::App& app);
void addSweepCommand(CLI::App& app);
void addInfoCommand(CLI::App& app);
void addSafetyCommand(CLI::App& app);
void addDynCommand(CLI::App& app);
void addExportCommand(CLI::App& app);
void addIdentifyCommand(CLI::App& app);

}  // namespace omniwbc::cli
