#pragma once
// Reading wheel-load experiments (docs/identification.md) for the chassis mass
// and centre-of-mass identification.
#include <string>

#include "omniwbc/identification/com_from_wheel_loads.hpp"

namespace omniwbc {

/// Reads and validates the documented YAML format (docs/identification.md).
WheelLoadExperiment loadWheelLoadExperiment(const std::string& path);
WheelLoadExperiment parseWheelLoadExperiment(const std::string& text, const std::string& source);

}  // namespace omniwbc
