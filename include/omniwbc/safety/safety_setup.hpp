#pragma once
// What a Safe Motion Unit is built from (docs/safety.md): the points of
// interest, the safety curves and the settings; io/safety_files.hpp reads it.
#include <optional>
#include <string>
#include <string_view>

#include "omniwbc/safety/safe_motion_unit.hpp"

namespace omniwbc {

struct SafetySetup {
  std::vector<PointOfInterest> pois;
  SafetyCurveSet curves;
  SafetyConfig config;
};

/// The moving bodies as files and the command line name them: "base", "arm"
/// or "both" (the whole body); nullopt for anything else.
std::optional<Bodies> movingBodiesFromName(std::string_view name) noexcept;
inline constexpr const char* kMovingBodiesNames = "base, arm, both";

}  // namespace omniwbc
