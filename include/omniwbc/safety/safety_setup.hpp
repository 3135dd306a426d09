#pragma once
// What a Safe Motion Unit is built from, as read from a file section
// (docs/safety.md): the points of interest, the safety curves and the settings.
#include <string>

#include "omniwbc/safety/safe_motion_unit.hpp"

namespace omniwbc {

struct SafetySetup {
  std::vector<PointOfInterest> pois;
  SafetyCurveSet curves;
  SafetyConfig config;
};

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
