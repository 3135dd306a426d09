#include "omniwbc/safety/safe_motion_unit.hpp"

#include <cmath>
#include <limits>

#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"

namespace omniwbc {

const char* toString(SmuRow row) noexcept {
  switch (row) {
    case SmuRow::VehiclePoiVehicleMoves: return "vehicle POI, vehicle moves: M_v + M_a,up, J_v";
    case SmuRow::VehiclePoiArmMoves: return "vehicle POI, arm moves: no SMU";
    case SmuRow::VehiclePoiBothMove: return "vehicle POI, arm + vehicle move: M_v + M_a,up, J_v";
    case SmuRow::ArmPoiArmMoves: return "arm POI, arm moves: M_a, J_a";
    case SmuRow::ArmPoiVehicleMoves: return "arm POI, vehicle moves: M_v + M_a,up, J_v";
    case SmuRow::ArmPoiBothMove: return "arm POI, arm + vehicle move: M, J_b";
  }
  return "?";
}

SmuRow smuRow(const Model& model, int body, Bodies moving) noexcept {
  const bool on_vehicle = model.n_base > 0 && body <= Model::kChassisBody;
  if (on_vehicle) {
    if (moving == Bodies::Base) return SmuRow::VehiclePoiVehicleMoves;
    if (moving == Bodies::Arm) return SmuRow::VehiclePoiArmMoves;
    return SmuRow::VehiclePoiBothMove;
  }
  if (model.n_base == 0 || moving == Bodies::Arm) return SmuRow::ArmPoiArmMoves;
  if (moving == Bodies::Base) return SmuRow::ArmPoiVehicleMoves;
  return SmuRow::ArmPoiBothMove;
}

Bodies smuSelection(SmuRow row) noexcept {
  switch (row) {
    case SmuRow::ArmPoiArmMoves: return Bodies::Arm;
    case SmuRow::ArmPoiBothMove: return Bodies::Whole;
    default: return Bodies::Base;  // M_v + M_a,up is the base block of the whole-body M
  }
}

SafeMotionUnit::SafeMotionUnit(ModelPtr model, std::vector<PointOfInterest> pois, SafetyCurveSet curves,
                               SafetyConfig config)
    : SafeMotionUnit(modelOf(model, "SafeMotionUnit"), model, std::move(pois), std::move(curves), config) {}

SafeMotionUnit::SafeMotionUnit(const Model& model, ModelPtr owner, std::vector<PointOfInterest> pois,
                               SafetyCurveSet curves, SafetyConfig config)
    : owner_(std::move(owner)), model_(model), pois_(std::move(pois)), curves_(std::move(curves)), cfg_(config), data_(model),
      ts_base_(model, model.n_base > 0 ? Bodies::Base : Bodies::Arm), ts_arm_(model, Bodies::Arm),
      ts_whole_(model, Bodies::Whole), J_(6, model.nv), qd_(Eigen::VectorXd::Zero(model.nv)),

      was_active_(pois_.size(), false) {
  if (!(cfg_.speed_margin > 0 && cfg_.speed_margin <= 1)) throw Error("safety.speed_margin", "must be in (0, 1]");
  if (!(cfg_.distance_threshold >= 0) || !(cfg_.hysteresis >= 0) || !(cfg_.approach_speed >= 0) ||
      !(cfg_.max_rate_change >= 0))
    throw Error("safety", "distance_threshold, hysteresis, approach_speed and max_rate_change must not be negative");
  if (cfg_.reference_frame >= static_cast<int>(model.frames.size())) throw Error("safety.reference_frame", "unknown frame");
  for (const PointOfInterest& p : pois_) {
    const std::string where = "point of interest '" + p.name + "'";
    if (p.body < 0 || p.body >= model.nv) throw Error(where, "is on an unknown link");
    if (!p.point.allFinite()) throw Error(where, "position is not finite");
    if (!p.along_motion && !(p.direction.allFinite() && p.direction.norm() > 1e-9))
      throw Error(where, "direction must be a non-zero vector");
    const SafetyCurve* c = curves_.find(p.primitive, p.region);
    if (!c)
      throw Error(where, std::string("no safety curve for primitive '") + toString(p.primitive) + "' and region '" +
                             toString(p.region) + "'");
    curve_of_.push_back(c);
  }
  for (PointOfInterest& p : pois_)
    if (!p.along_motion) p.direction.normalize();
}

SafetyResponse SafeMotionUnit::makeResponse() const {
  SafetyResponse r;
  r.pois.resize(pois_.size());
  return r;
}

void SafeMotionUnit::reset() noexcept { std::fill(was_active_.begin(), was_active_.end(), false); }

namespace {

// The stages of SafeMotionUnit::evaluate (Algorithm 1), each allocation-free and noexcept.

/// Whole-body motion with the base rates the set point asks for (SafetyRequest::base_rates).
bool baseRatesGiven(const SafetyRequest& req) noexcept {
  return req.moving == Bodies::Whole && req.base_rates.allFinite();
}

/// The bodies whose J-bar maps the desired twist to joint rates: the arm when the
/// base rates are given (it makes up the rest of the twist), else the moving bodies.
Bodies twistBodies(const SafetyRequest& req) noexcept { return baseRatesGiven(req) ? Bodies::Arm : req.moving; }

/// The unit's task space of each selection, and which of them have M's block factored this evaluation.
class Workspaces {
 public:
  Workspaces(TaskSpace& base, TaskSpace& arm, TaskSpace& whole) noexcept : ts_{&base, &arm, &whole} {}

  TaskSpace& of(Bodies b) noexcept { return *ts_[index(b)]; }
  /// The workspace of the desired twist's J-bar (twistBodies).
  TaskSpace& workspaceFor(const SafetyRequest& req) noexcept { return of(twistBodies(req)); }
  /// computeTaskSpace on workspaceFor(req) left its factor of M in place.
  void twistFactored(const SafetyRequest& req) noexcept { factored_[index(twistBodies(req))] = true; }
  /// The selection's task space with the Cholesky factor of its block of M (computed once).
  Status factored(const Model& model, const Data& data, Bodies b, TaskSpace*& out) noexcept {
    const int k = index(b);
    if (!factored_[k]) {
      if (Status s = factorSelectionInertia(model, data, *ts_[k]); s != Status::Ok) return s;
      factored_[k] = true;
    }
    out = ts_[k];
    return Status::Ok;
  }

 private:
  static int index(Bodies b) noexcept { return b == Bodies::Base ? 0 : b == Bodies::Arm ? 1 : 2; }
  TaskSpace* ts_[3];
  bool factored_[3] = {false, false, false};
};

/// The request's sizes and finite values; Ok or the status to answer with.
Status checkRequest(const Model& model, std::size_t n_pois, const SafetyRequest& req,
                    const SafetyResponse& res) noexcept {
  if (res.pois.size() != n_pois || req.q.size() != model.nv) return Status::InvalidSize;
  if (!req.q.allFinite() || !req.twist.allFinite() || !req.humans.allFinite()) return Status::NonFinite;
  if (model.n_base == 0 && req.moving != Bodies::Arm) return Status::InvalidSize;
  return Status::Ok;
}

/// The frame of the desired twist: the configured one, else V when only the base moves, else the tool.
int twistFrame(const SafetyConfig& cfg, const Model& model, const SafetyRequest& req) noexcept {
  return cfg.reference_frame >= 0 ? cfg.reference_frame
         : req.moving == Bodies::Base ? model.vehicle_frame
                                      : model.tool_frame;
}

/// Step 2: the joint rates qd of the desired twist (minimum kinetic energy: J-bar,
/// eq. 2.53b), or the given base rates and J-bar of the arm for the rest of the twist.
/// Kinematics and M only (no velocities: the SMU works on desired rates).
Status jointRatesOfTwist(const Model& model, Data& data, int frame, const SafetyRequest& req, TaskSpace& moving,
                         Eigen::VectorXd& qd) noexcept {
  qd.setZero();
  if (Status s = crba(model, data, req.q); s != Status::Ok) return s;
  if (Status s = frameJacobian(model, data, frame, data.J); s != Status::Ok) return s;
  TaskSpaceOptions opt;
  opt.with_mu = false;
  opt.with_nullspace = false;
  if (computeTaskSpace(model, data, frame, data.J, moving, opt) != Status::Ok) {
    opt.damping = 1e-3;  // near a singularity: the robust mode keeps the mapping bounded
    if (Status s = computeTaskSpace(model, data, frame, data.J, moving, opt); s != Status::Ok) return s;
  }
  if (baseRatesGiven(req)) {
    // The base as the set point moves it; the arm makes up the rest of the twist.
    qd.head<3>() = req.base_rates;
    const Vec6 rest = req.twist - data.J.leftCols<3>() * req.base_rates;
    qd.segment(moving.offset, moving.n).noalias() = moving.Jbar * rest;
  } else {
    qd.segment(moving.offset, moving.n).noalias() = moving.Jbar * req.twist;
  }
  return Status::Ok;
}

/// The POI's distance to the nearest person (in the plane) and whether it is
/// active: within threshold + look-ahead, with hysteresis on leaving.
void poiProximity(const SafetyConfig& cfg, const SafetyRequest& req, bool& was_active, PoiReport& r) noexcept {
  const double on = cfg.distance_threshold + cfg.lookahead();
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index h = 0; h < req.humans.cols(); ++h)
    d = std::min(d, (req.humans.col(h).head<2>() - r.position.head<2>()).norm());
  r.distance = d;
  r.within_threshold = d < cfg.distance_threshold;
  r.active = was_active ? d < on + cfg.hysteresis : d < on;
  was_active = r.active;
}

/// The POI's velocity J_p qd from its own Jacobian (left in J), and its direction u:
/// the given one, or along the motion (the link's x axis when it does not move).
Status poiVelocity(const Model& model, const Data& data, const PointOfInterest& p, const Eigen::VectorXd& qd,
                   Matrix6X& J, PoiReport& r) noexcept {
  if (Status s = pointJacobian(model, data, p.body, p.point, J); s != Status::Ok) return s;
  r.velocity = J.topRows<3>() * qd;
  const double speed = r.velocity.norm();
  r.direction = p.along_motion ? (speed > 1e-12 ? Vec3(r.velocity / speed) : Vec3(data.oMi[p.body].R.col(0)))
                               : Vec3(data.oMi[p.body].R * p.direction);
  return Status::Ok;
}

/// Steps 3-4: the reflected mass along u (eq. 2.83) with the row's M and J (Table 2.1),
/// in r.reflected_mass and r.status; returns only a failure to factor M.
Status poiReflectedMass(const Model& model, const Data& data, Workspaces& ws, const Matrix6X& J,
                        PoiReport& r) noexcept {
  TaskSpace* ts = nullptr;
  if (Status s = ws.factored(model, data, smuSelection(r.row), ts); s != Status::Ok) return s;
  r.status = reflectedMassFactored(*ts, J, r.direction, r.reflected_mass);
  return Status::Ok;
}

/// Steps 5-8: the safe speed of that mass on the POI's curve, the speed along u
/// (eq. 2.82) and the scaling that brings an active POI under its limit.
void poiScaling(const SafetyConfig& cfg, const SafetyCurve& curve, PoiReport& r) noexcept {
  // A direction the bodies cannot move the point in has no mass along it and no speed either.
  r.v_safe = r.status == Status::Ok ? curve.speed(r.reflected_mass) : std::numeric_limits<double>::infinity();
  r.v_u = std::abs(r.velocity.dot(r.direction));  // eq. 2.82
  const double target = cfg.speed_margin * r.v_safe;
  if (r.active && r.v_u > target) r.scaling = target / r.v_u;
}

}  // namespace

Status SafeMotionUnit::evaluate(const SafetyRequest& req, SafetyResponse& res) noexcept {
  res.scaling = 0.0;  // the safe answer until the evaluation succeeds: stop
  res.safe_twist.setZero();
  res.limiting_poi = -1;
  auto fail = [&](Status s) {
    res.status = s;
    return s;
  };
  if (Status s = checkRequest(model_, pois_.size(), req, res); s != Status::Ok) return fail(s);
  Workspaces ws(ts_base_, ts_arm_, ts_whole_);
  TaskSpace& moving = ws.workspaceFor(req);
  if (Status s = jointRatesOfTwist(model_, data_, twistFrame(cfg_, model_, req), req, moving, qd_); s != Status::Ok)
    return fail(s);
  ws.twistFactored(req);
  double s_min = 1.0;
  for (std::size_t i = 0; i < pois_.size(); ++i) {
    const PointOfInterest& p = pois_[i];
    PoiReport& r = res.pois[i];
    r = PoiReport{};
    r.row = smuRow(model_, p.body, req.moving);
    r.position = data_.oMi[p.body].act(p.point);
    bool was_active = was_active_[i];
    poiProximity(cfg_, req, was_active, r);
    was_active_[i] = was_active;
    if (r.row == SmuRow::VehiclePoiArmMoves) continue;  // no SMU: the point does not move
    if (Status s = poiVelocity(model_, data_, p, qd_, J_, r); s != Status::Ok) return fail(s);
    if (Status s = poiReflectedMass(model_, data_, ws, J_, r); s != Status::Ok) return fail(s);
    poiScaling(cfg_, *curve_of_[i], r);
    if (r.scaling < s_min) {
      s_min = r.scaling;
      res.limiting_poi = static_cast<int>(i);
    }
  }
  res.scaling = s_min;
  res.safe_twist = s_min * req.twist;  // step 9: the same path, slower
  res.status = Status::Ok;
  return Status::Ok;
}

}  // namespace omniwbc
