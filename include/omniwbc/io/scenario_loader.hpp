#pragma once
// Reading scenario files (docs/scenario-format.md).
#include <string>
#include <vector>

#include "omniwbc/sim/scenario.hpp"

namespace omniwbc {

/// Reads a scenario file: one Scenario per variant (one if it lists none).
/// Throws omniwbc::Error "file:line:col: field 'a.b': problem" on anything
/// malformed, unknown or out of range. The robot is loaded to check the
/// frame, link and vector sizes.
std::vector<Scenario> loadScenarios(const std::string& path);
/// The same from text; relative robot paths are taken from base_dir.
std::vector<Scenario> loadScenariosYaml(const std::string& text, const std::string& source_name,
                                        const std::string& base_dir);

/// The model a scenario runs on: Scenario::model, or (when it is not set) its
/// robot file loaded, with decouple_base applied.
ModelPtr scenarioModel(const Scenario& scenario);
}  // namespace omniwbc
