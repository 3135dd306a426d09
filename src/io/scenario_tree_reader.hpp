#pragma once
// Reading one scenario from a parsed YAML tree (scenario_loader.cpp), for the
// sweep study, which builds a tree per run.
#include <memory>
#include <string>

#include "yaml_reader.hpp"
#include "omniwbc/sim/scenario.hpp"

namespace omniwbc::detail {

class ScenarioTreeReader {
 public:
  virtual ~ScenarioTreeReader() = default;
  /// The scenario of a tree (the file's root, or one with some fields replaced);
  /// robot models are loaded once per reader. Throws Error "file:line:col: ...".
  virtual Scenario read(const YAML::Node& root, const std::string& name, const std::string& variant) = 0;
};

/// A reader of trees from r's file; r must outlive it; relative paths from base_dir.
std::unique_ptr<ScenarioTreeReader> makeScenarioTreeReader(const YamlReader& r, std::string base_dir);

}  // namespace omniwbc::detail
