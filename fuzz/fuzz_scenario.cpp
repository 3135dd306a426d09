// The scenario reader (loadScenariosYaml, docs/scenario-format.md) on arbitrary
// text; relative robot paths are taken from scenarios/thesis/ (the shipped
// scenarios name "default" or ../../robots/...). A scenario it accepts has a
// finite, positive duration and step.
#include "fuzz_common.hpp"
#include "omniwbc/io/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  static const std::string base_dir = fuzz::sourceDir() + "/scenarios/thesis";
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::onlyOmniwbcErrors([&] {
    const std::vector<Scenario> scenarios = loadScenariosYaml(text, "fuzz.yaml", base_dir);
    fuzz::require(!scenarios.empty(), "a scenario file gave no scenario");
    for (const Scenario& s : scenarios) {
      fuzz::require(std::isfinite(s.duration) && s.duration > 0, "an accepted scenario has a bad duration");
      fuzz::require(std::isfinite(s.plant.dt) && s.plant.dt > 0, "an accepted scenario has a bad time step");
    }
  });
  return 0;
}
