#pragma once
// Reading the Safe Motion Unit's files (docs/safety.md): tabulated safety
// curves and `omniwbc safety check` request files.
#include <memory>
#include <string>

#include "omniwbc/safety/safety_setup.hpp"

namespace omniwbc {

/// A curve file (YAML, docs/safety.md); `iso_default: true` in it adds the ISO curves under the file's.
SafetyCurveSet loadSafetyCurves(const std::string& path);
SafetyCurveSet loadSafetyCurvesYaml(const std::string& text, const std::string& source_name);

/// A request file of `omniwbc safety check` (docs/safety.md): the setup plus
/// one request. Throws omniwbc::Error "file:line:col: field 'a.b': problem".
struct SafetyCheck {
  std::shared_ptr<const Model> model;  ///< the file's robot
  SafetySetup setup;
  SafetyRequest request;
};
SafetyCheck loadSafetyCheck(const std::string& path);
SafetyCheck loadSafetyCheckYaml(const std::string& text, const std::string& source_name, const std::string& base_dir);

}  // namespace omniwbc
