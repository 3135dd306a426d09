#pragma once
// The sweep section of a scenario file (docs/sweeps.md), and setting a value
// at a path such as controller.stiffness[0] in a YAML tree.
#include <string>

#include "yaml_reader.hpp"
#include "omniwbc/sim/sweep.hpp"

namespace omniwbc::detail {

/// Reads and validates `sweep:` (samples, seed, tolerance, parameters); an
/// identification file is read relative to base_dir.
SweepSpec readSweepSpec(const YamlReader& r, const YAML::Node& sweep, const std::string& base_dir);

/// Sets the number at `path` in root: map keys are created, a list index must
/// exist or be the next one (appended). Returns "" or what is wrong.
std::string setAtPath(YAML::Node root, const std::string& path, double value);

}  // namespace omniwbc::detail
