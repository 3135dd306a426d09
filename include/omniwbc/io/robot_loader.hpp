#pragma once
// Reading robot descriptions: the omniwbc YAML format (docs/robot-format.md)
// and URDF. Every reader validates everything and throws omniwbc::Error naming
// the file, the field path or link, and the problem.
#include <string>

#include "omniwbc/model/model.hpp"

namespace omniwbc {

/// Loads a YAML or URDF robot file, chosen by its extension (.urdf/.xml = URDF).
Model loadRobot(const std::string& path);

/// Parses the YAML format from a string; source_name is used in messages.
Model loadRobotYaml(const std::string& text, const std::string& source_name);

/// Parses a URDF document from a string; source_name is used in messages.
Model loadRobotUrdf(const std::string& xml, const std::string& source_name);

/// The embedded default robot (robots/rbkairos_panda.yaml).
Model loadDefaultRobot();

/// Text of the embedded default robot file.
const std::string& defaultRobotYaml();

}  // namespace omniwbc
