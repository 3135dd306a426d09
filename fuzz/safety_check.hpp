#pragma once
// The Safe Motion Unit's contract (docs/safety.md, issue 17 item 2), checked
// on every evaluation of the fuzz targets: never "safe" for a non-finite or
// absurd request; a status other than Ok stops (s = 0, safe twist 0); with Ok,
// s in [0, 1], a finite safe twist, and every POI with a person within the
// threshold has a finite reflected mass.
#include "fuzz_common.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"

namespace omniwbc::fuzz {

inline void checkSafetyResponse(const Model& model, const SafetyRequest& req, Status s, const SafetyResponse& res) {
  require(res.status == s, "SafetyResponse::status differs from evaluate()'s");
  if (s != Status::Ok) {
    require(res.scaling == 0.0, "a refused request does not give s = 0:", toString(s));
    require(res.safe_twist.isZero(0.0), "a refused request does not give a zero safe twist");
    return;
  }
  // Ok: the request was good.
  require(req.q.size() == model.nv, "Ok for a q of the wrong size");
  require(finite(req.q) && finite(req.twist) && finite(req.humans) && finite(req.measured_rates) &&
              !std::isinf(req.time_rate),
          "Ok for a non-finite request");
  constexpr double kMaxRate = 1e3;  // docs/safety.md "Bad requests": no robot moves faster
  require(req.twist.cwiseAbs().maxCoeff() <= kMaxRate, "Ok for an absurd twist");
  require(std::isfinite(res.scaling) && res.scaling >= 0.0 && res.scaling <= 1.0, "s outside [0, 1]");
  require(finite(res.safe_twist), "a non-finite safe twist");
  require(res.safe_twist.cwiseAbs().maxCoeff() <= req.twist.cwiseAbs().maxCoeff() * (1 + 1e-12) + 1e-300,
          "the safe twist is faster than the request");
  for (const PoiReport& r : res.pois) {
    if (r.within_threshold || r.active)
      require(std::isfinite(r.reflected_mass) && r.reflected_mass >= 0.0,
              "a POI near a person has a non-finite reflected mass");
    if (r.active) {
      require(std::isfinite(r.v_safe) && std::isfinite(r.v_u), "an active POI has a non-finite speed");
      require(r.scaling >= 0.0 && r.scaling <= 1.0 && res.scaling <= r.scaling + 1e-12,
              "an active POI's scaling is outside [0, 1] or below the response's");
    }
  }
}

}  // namespace omniwbc::fuzz
