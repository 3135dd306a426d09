// The motion-log reader (loadMotionLog, docs/identification.md "Log format")
// on arbitrary bytes for the default robot (a path-only reader: the input goes
// through a temporary file). Every sample it returns is finite and sized nv;
// a short log (at most 64 samples) then goes to the payload identification of
// `omniwbc identify inertia`, which gives finite values or omniwbc::Error.
#include "fuzz_common.hpp"
#include "omniwbc/io/motion_log.hpp"
#include "omniwbc/io/robot_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  static const Model model = loadDefaultRobot();
  fuzz::TempFile file(data, size, ".csv");
  fuzz::onlyOmniwbcErrors([&] {
    const std::vector<MotionSample> log = loadMotionLog(model, file.path());
    for (const MotionSample& s : log) {
      fuzz::require(s.q.size() == model.nv && s.qd.size() == model.nv && s.qdd.size() == model.nv &&
                        s.tau.size() == model.nv,
                    "a motion sample of the wrong size");
      fuzz::require(fuzz::finite(s.q) && fuzz::finite(s.qd) && fuzz::finite(s.qdd) && fuzz::finite(s.tau),
                    "a non-finite motion sample");
    }
    if (log.empty() || log.size() > 64) return;
    const InertiaEstimate est = identifyInertia(model, InertiaTarget::Payload, model.tool_frame, log);
    fuzz::require(fuzz::finite(est.value) && std::isfinite(est.residual_rms) && std::isfinite(est.inertia.mass),
                  "the identification of a motion log gives non-finite values");
  });
  return 0;
}
