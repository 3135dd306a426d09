// The safety curve reader (loadSafetyCurvesYaml, docs/safety.md "Safety
// curves") on arbitrary text. Every curve it accepts gives, for any reflected
// mass, a finite speed >= 0 that does not increase with the mass (the
// documented monotone cubic never overshoots), and 0 for m <= 0 or NaN.
#include <array>

#include "fuzz_common.hpp"
#include "omniwbc/io/safety_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::onlyOmniwbcErrors([&] {
    const SafetyCurveSet set = loadSafetyCurvesYaml(text, "fuzz.yaml");
    static constexpr std::array<double, 16> kMasses = {1e-300, 1e-6, 0.01, 0.1, 0.5, 1,   1.5,   2,
                                                       3.7,    5,    10,   20,  50,  1e3, 1e200, 1e308};
    for (const SafetyCurve& c : set.curves()) {
      fuzz::require(c.speed(0.0) == 0.0 && c.speed(-1.0) == 0.0 && c.speed(std::nan("")) == 0.0,
                    "a safety curve is not 0 for m <= 0 or NaN");
      double last = std::numeric_limits<double>::infinity();
      for (const double m : kMasses) {
        const double v = c.speed(m);
        fuzz::require(std::isfinite(v) && v >= 0.0, "a safety curve gives a non-finite or negative speed");
        fuzz::require(v <= last * (1 + 1e-12), "a safety curve's speed increases with the mass");
        last = v;
      }
      const double v_inf = c.speed(std::numeric_limits<double>::infinity());
      fuzz::require(std::isfinite(v_inf) && v_inf >= 0.0, "a safety curve is not finite at m = inf");
    }
  });
  return 0;
}
