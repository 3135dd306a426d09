#pragma once
// What a Safe Motion Unit is built from, as read from a file section
// (docs/safety.md): the points of interest, the safety curves and the settings.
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

/// A request file of `omniwbc safety check` (docs/safety.md): the setup plus
/// one request. Throws omniwbc::Error "file:line:col: field 'a.b': problem".
struct SafetyCheck {
  Model model;  ///< the file's robot (keep the SafetyCheck alive while a unit uses it)
  SafetySetup setup;
  SafetyRequest request;
};
SafetyCheck loadSafetyCheck(const std::string& path);
SafetyCheck loadSafetyCheckYaml(const std::string& text, const std::string& source_name, const std::string& base_dir);

}  // namespace omniwbc
