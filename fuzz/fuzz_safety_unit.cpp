// The Safe Motion Unit (safety/safe_motion_unit.hpp) fed arbitrary requests:
// the unit of examples/safety/person_near_tool.yaml (the default robot's POIs,
// the ISO curves), then up to 8 evaluations (the hysteresis and the protective
// stop carry over between them) of a request whose every number is the file's,
// a small offset from it, or a hostile value (NaN, +-inf, +-1e308, 1e155, a
// denormal, raw bytes); moving bodies, people (0 to 3) and the optional parts
// (base rates, measured rates, time rate) chosen by the bytes.
// Contract: fuzz/safety_check.hpp (never "safe" for a bad request).
#include <array>

#include "fuzz_common.hpp"
#include "safety_check.hpp"
#include "omniwbc/io/safety_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omniwbc;
  static const SafetyCheck check = loadSafetyCheck(fuzz::sourceDir() + "/examples/safety/person_near_tool.yaml");
  static SafeMotionUnit smu(check.model, check.setup.pois, check.setup.curves, check.setup.config);
  static SafetyResponse res = smu.makeResponse();
  static constexpr std::array<Bodies, 3> kMoving = {Bodies::Whole, Bodies::Base, Bodies::Arm};
  smu.reset();
  fuzz::Bytes in(data, size);
  const Model& m = *check.model;
  SafetyRequest req = check.request;
  for (int k = 0; k < 8 && (k == 0 || !in.empty()); ++k) {
    if (!req.q.allFinite() || req.q.cwiseAbs().maxCoeff() > 1e3) req.q = check.request.q;  // else the walk sticks at NaN
    if (!req.twist.allFinite() || req.twist.cwiseAbs().maxCoeff() > 1e3) req.twist = check.request.twist;
    if (!req.base_rates.allFinite()) req.base_rates = check.request.base_rates;
    in.perturb(req.q, 0.5);
    in.perturb(req.twist, 0.5);
    req.moving = kMoving[in.choice(3)];
    const int people = in.choice(4, 1);
    Eigen::Matrix3Xd humans(3, people);
    for (int j = 0; j < people; ++j) {
      Eigen::Vector3d h = check.request.humans.cols() > 0 ? Eigen::Vector3d(check.request.humans.col(0))
                                                          : Eigen::Vector3d(0.5, 0.5, 1.0);
      in.perturb(h, 1.0);
      humans.col(j) = h;
    }
    req.humans = humans;
    if (in.choice(2) == 1) in.perturb(req.base_rates, 0.5);
    if (in.choice(2) == 1) {
      req.measured_rates = Eigen::VectorXd::Zero(m.nv);
      in.perturb(req.measured_rates, 0.5);
    } else {
      req.measured_rates.resize(0);
    }
    req.time_rate = in.choice(2) == 1 ? in.number(1.0, 0.5) : std::numeric_limits<double>::quiet_NaN();
    const Status s = smu.evaluate(req, res);
    fuzz::checkSafetyResponse(m, req, s, res);
  }
  return 0;
}
