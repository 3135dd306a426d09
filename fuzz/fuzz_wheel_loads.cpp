// The wheel-load reader (parseWheelLoadExperiment, docs/identification.md) on
// arbitrary text, then the identification `omniwbc identify com` runs. An
// experiment it accepts gives a finite, positive mass and a finite centre of
// mass, or omniwbc::Error (inconsistent readings); the uncertainty methods
// (with a Monte Carlo of at most 2000 samples, to keep the target fast) give
// finite numbers.
#include "fuzz_common.hpp"
#include "omniwbc/io/wheel_load_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::onlyOmniwbcErrors([&] {
    WheelLoadExperiment e = parseWheelLoadExperiment(text, "fuzz.yaml");
    const ComEstimate est = estimateCom(e);
    fuzz::require(std::isfinite(est.mass) && est.mass > 0.0, "identified a non-finite or non-positive mass");
    fuzz::require(std::isfinite(est.raw_mass) && est.raw_mass > 0.0, "a non-finite or non-positive raw mass");
    fuzz::require(fuzz::finite(est.com) && fuzz::finite(est.raw_com), "identified a non-finite centre of mass");
    e.mc_samples = std::min(e.mc_samples, 2000);
    const ComResult r = identifyCom(e);
    for (const ComUncertainty& u : r.uncertainty)
      fuzz::require(fuzz::finite(u.value) && fuzz::finite(u.low) && fuzz::finite(u.high) && fuzz::finite(u.covariance),
                    "a non-finite uncertainty:", u.method.c_str());
  });
  return 0;
}
