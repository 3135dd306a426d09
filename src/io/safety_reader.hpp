#pragma once
// Reading a `safety` section (docs/safety.md) in scenario and request files.
#include "yaml_reader.hpp"
#include "omniwbc/safety/safety_setup.hpp"

namespace omniwbc::detail {

/// {points_of_interest: robot | [list], curves: iso | FILE, transient_factor,
///  distance_threshold, hysteresis, approach_speed, max_rate_change, reference_frame}
/// plus the keys listed in `extra` (left to the caller).
SafetySetup readSafetySetup(const YamlReader& r, const YAML::Node& node, const std::string& path, const Model& model,
                            const std::string& base_dir, std::initializer_list<const char*> extra);

}  // namespace omniwbc::detail
