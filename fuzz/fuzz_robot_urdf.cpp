// The URDF reader (loadRobotUrdf) on arbitrary text.
#include "model_check.hpp"
#include "omniwbc/io/robot_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::onlyOmniwbcErrors([&] { fuzz::checkLoadedModel(loadRobotUrdf(text, "fuzz.urdf")); });
  return 0;
}
