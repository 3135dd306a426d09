// The request files of `omniwbc safety check` (loadSafetyCheckYaml,
// docs/safety.md) on arbitrary text, then the Safe Motion Unit built from the
// file and evaluated on its request, as the CLI does (apps/omniwbc/cmd_safety.cpp).
// Robot paths are taken from examples/safety/.
#include "fuzz_common.hpp"
#include "safety_check.hpp"
#include "omniwbc/io/safety_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  static const std::string base_dir = fuzz::sourceDir() + "/examples/safety";
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::onlyOmniwbcErrors([&] {
    const SafetyCheck c = loadSafetyCheckYaml(text, "fuzz.yaml", base_dir);
    fuzz::require(c.model != nullptr, "a request file gave no robot");
    SafeMotionUnit smu(c.model, c.setup.pois, c.setup.curves, c.setup.config);
    SafetyResponse res = smu.makeResponse();
    const Status s = smu.evaluate(c.request, res);
    fuzz::checkSafetyResponse(*c.model, c.request, s, res);
  });
  return 0;
}
