#include "omniwbc/safety/safe_motion_unit.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"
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
      qd_measured_(Eigen::VectorXd::Zero(model.nv)),
      was_active_(pois_.size(), false) {
  if (model.n_base != 0 && model.n_base != Model::kBaseDofs)
    throw Error("SafeMotionUnit", cat("the model has ", model.n_base,
                                      " base coordinates (wheel joints?): the unit needs the planar-base model "
                                      "(x, y, phi; n_base = 3) or a fixed-base arm, so it knows which links are the vehicle"));
  if (!(cfg_.speed_margin > 0 && cfg_.speed_margin <= 1)) throw Error("safety.speed_margin", "must be in (0, 1]");
  if (!(cfg_.still_speed > 0) || !(cfg_.measured_rate_floor > 0 && cfg_.measured_rate_floor <= 1))
    throw Error("safety", "still_speed must be positive and measured_rate_floor in (0, 1]");
  if (!(cfg_.release_ratio > 0 && cfg_.release_ratio <= cfg_.stop_ratio))
    throw Error("safety", "release_ratio must be in (0, stop_ratio]");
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

void SafeMotionUnit::reset() noexcept {
  std::fill(was_active_.begin(), was_active_.end(), false);
  stopping_ = false;
}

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
  if (req.measured_rates.size() != 0 && req.measured_rates.size() != model.nv) return Status::InvalidSize;
  // A non-finite measured rate is a sensor fault: stop (never the prediction alone).
  if (!req.measured_rates.allFinite()) return Status::NonFinite;
  if (std::isinf(req.time_rate)) return Status::NonFinite;
  // Finite but absurd: no robot moves at 1e155 m/s, no person stands 1e300 m away;
  // such numbers overflow the speeds and masses below (docs/safety.md, "Bad requests").
  constexpr double kMaxRate = 1e3, kMaxPosition = 1e6;  // m/s or rad/s; m
  auto beyond = [](const auto& v, double bound) { return v.size() > 0 && v.cwiseAbs().maxCoeff() > bound; };
  if (beyond(req.twist, kMaxRate) || beyond(req.measured_rates, kMaxRate) ||
      (req.base_rates.allFinite() && beyond(req.base_rates, kMaxRate)) || beyond(req.q, kMaxPosition) ||
      beyond(req.humans, kMaxPosition) ||
      req.time_rate > kMaxRate)
    return Status::OutOfRange;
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
/// active: within threshold + look-ahead, with hysteresis on leaving. The
/// look-ahead covers the person's approach (approach_speed) and the POI's own
/// (its speed now, `speed_now`) over the slow-down of 1 / max_rate_change.
void poiProximity(const SafetyConfig& cfg, const SafetyRequest& req, double speed_now, bool& was_active,
                  PoiReport& r) noexcept {
  r.lookahead = cfg.lookahead() + (cfg.max_rate_change > 0 ? speed_now / cfg.max_rate_change : 0.0);
  const double on = cfg.distance_threshold + r.lookahead;
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index h = 0; h < req.humans.cols(); ++h)
    d = std::min(d, (req.humans.col(h).head<2>() - r.position.head<2>()).norm());
  r.distance = d;
  r.within_threshold = d < cfg.distance_threshold;
  r.active = was_active ? d < on + cfg.hysteresis : d < on;
  was_active = r.active;
}

/// The measured rates of the request, if it has them (nv entries, all finite).
bool measuredRatesGiven(const SafetyRequest& req) noexcept {
  return req.measured_rates.size() != 0 && req.measured_rates.allFinite();
}

/// What a measured speed is divided by to refer it to the nominal twist.
double measuredRateDivisor(const SafetyConfig& cfg, const SafetyRequest& req) noexcept {
  return std::isnan(req.time_rate) ? 1.0 : std::max(req.time_rate, cfg.measured_rate_floor);
}

/// 1 / m along u for the row's bodies (u^T J_tr M^-1 J_tr^T u); 0 where they cannot move the point.
double inverseMass(TaskSpace& ts, const Matrix6X& J, const Vec3& u) noexcept {
  double m = 0;
  return reflectedMassFactored(ts, J, u, m) == Status::Ok ? 1.0 / m : 0.0;
}

/// The direction of the largest reflected mass the row's bodies give the point:
/// the eigenvector of the smallest eigenvalue of A = J_tr M^-1 J_tr^T among the
/// directions they can move it in (A from six quadratic forms, by polarization).
/// Singular when they cannot move it at all.
Status worstCaseDirection(TaskSpace& ts, const Matrix6X& J, Vec3& u, double& mass) noexcept {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i) A(i, i) = inverseMass(ts, J, Vec3::Unit(i));
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const double both = inverseMass(ts, J, Vec3::Unit(i) + Vec3::Unit(j));  // along (e_i + e_j) / sqrt(2)
      A(i, j) = A(j, i) = both - 0.5 * (A(i, i) + A(j, j));
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (eig.info() != Eigen::Success) return Status::Singular;
  const Eigen::Vector3d& lambda = eig.eigenvalues();  // ascending
  const double tol = std::max(1e-15, 1e-9 * lambda[2]);
  for (int k = 0; k < 3; ++k)
    if (lambda[k] > tol) {
      u = eig.eigenvectors().col(k);
      mass = 1.0 / lambda[k];
      return Status::Ok;
    }
  return Status::Singular;
}

/// The POI's predicted velocity J_p qd (nominal twist) and, with measured rates,
/// its measured velocity, from its own Jacobian (left in J).
Status poiVelocities(const Model& model, const Data& data, const PointOfInterest& p, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd* qd_measured, Matrix6X& J, PoiReport& r) noexcept {
  if (Status s = pointJacobian(model, data, p.body, p.point, J); s != Status::Ok) return s;
  r.velocity.noalias() = J.topRows<3>() * qd;
  if (qd_measured) r.measured_velocity.noalias() = J.topRows<3>() * *qd_measured;
  return Status::Ok;
}

/// Steps 3-4: u, the reflected mass along it (eq. 2.83) with the row's M and J
/// (Table 2.1), in r.direction, r.reflected_mass and r.status; returns only a
/// failure to factor M. A fixed u is the POI's; `along_motion` takes the
/// direction of the predicted and of the measured velocity (the larger of their
/// masses), or, when both are slower than still_speed, the worst-case direction.
Status poiDirectionAndMass(const Model& model, const Data& data, const SafetyConfig& cfg, Workspaces& ws,
                           const PointOfInterest& p, const Matrix6X& J, PoiReport& r) noexcept {
  TaskSpace* ts = nullptr;
  if (Status s = ws.factored(model, data, smuSelection(r.row), ts); s != Status::Ok) return s;
  if (!p.along_motion) {
    r.direction = data.oMi[p.body].R * p.direction;
    r.status = reflectedMassFactored(*ts, J, r.direction, r.reflected_mass);
    return Status::Ok;
  }
  const double v_pred = r.velocity.norm(), v_meas = r.measured_velocity.norm();
  if (v_pred < cfg.still_speed && v_meas < cfg.still_speed) {
    r.worst_case_direction = true;
    r.status = worstCaseDirection(*ts, J, r.direction, r.reflected_mass);
    if (r.status != Status::Ok) r.direction = data.oMi[p.body].R.col(0);
    return Status::Ok;
  }
  r.status = Status::Singular;
  r.reflected_mass = 0;
  const Vec3* dirs[2] = {v_pred >= cfg.still_speed ? &r.velocity : nullptr,
                         v_meas >= cfg.still_speed ? &r.measured_velocity : nullptr};
  for (const Vec3* v : dirs) {
    if (!v) continue;
    const Vec3 u = v->normalized();
    double m = 0;
    if (reflectedMassFactored(*ts, J, u, m) != Status::Ok || m <= r.reflected_mass) continue;
    r.reflected_mass = m;
    r.direction = u;
    r.status = Status::Ok;
  }
  if (r.status != Status::Ok) r.direction = (dirs[0] ? *dirs[0] : *dirs[1]).normalized();
  return Status::Ok;
}

/// Steps 5-8: the safe speed of that mass on the POI's curve, the speed along u
/// (eq. 2.82; an `along_motion` POI: its whole speed) predicted and measured
/// (referred to the nominal twist), the larger of them, and the scaling that
/// brings an active POI under its limit.
void poiScaling(const SafetyConfig& cfg, const SafetyCurve& curve, const PointOfInterest& p, double rate_divisor,
                PoiReport& r) noexcept {
  // A direction the bodies cannot move the point in has no mass along it and no speed either.
  r.v_safe = r.status == Status::Ok ? curve.speed(r.reflected_mass) : std::numeric_limits<double>::infinity();
  r.v_predicted = p.along_motion ? r.velocity.norm() : std::abs(r.velocity.dot(r.direction));  // eq. 2.82
  r.v_measured = (p.along_motion ? r.measured_velocity.norm() : std::abs(r.measured_velocity.dot(r.direction))) /
                 rate_divisor;
  r.v_u = std::max(r.v_predicted, r.v_measured);
  const double target = cfg.speed_margin * r.v_safe;
  if (r.active && r.v_u > target) r.scaling = target / r.v_u;
}

}  // namespace

Status SafeMotionUnit::evaluate(const SafetyRequest& req, SafetyResponse& res) noexcept {
  res.scaling = 0.0;  // the safe answer until the evaluation succeeds: stop
  res.safe_twist.setZero();
  res.protective_stop = false;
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
  const bool measured = cfg_.use_measured && measuredRatesGiven(req);
  if (measured) qd_measured_ = req.measured_rates;
  const double rate_divisor = measuredRateDivisor(cfg_, req);
  const double rate_now = std::isnan(req.time_rate) ? 1.0 : std::max(req.time_rate, 0.0);
  double s_min = 1.0, worst_measured = 0.0;  // the largest raw measured speed / v_safe of an active POI
  for (std::size_t i = 0; i < pois_.size(); ++i) {
    const PointOfInterest& p = pois_[i];
    PoiReport& r = res.pois[i];
    r = PoiReport{};
    r.row = smuRow(model_, p.body, req.moving);
    r.position = data_.oMi[p.body].act(p.point);
    const bool moves = r.row != SmuRow::VehiclePoiArmMoves;  // no SMU: the point does not move
    if (moves)
      if (Status s = poiVelocities(model_, data_, p, qd_, measured ? &qd_measured_ : nullptr, J_, r); s != Status::Ok)
        return fail(s);
    // Its speed now: the prediction at the clock's present rate, or what is measured.
    const double speed_now = moves ? std::max(r.velocity.norm() * rate_now, r.measured_velocity.norm()) : 0.0;
    bool was_active = was_active_[i];
    poiProximity(cfg_, req, speed_now, was_active, r);
    was_active_[i] = was_active;
    if (!moves) continue;
    if (Status s = poiDirectionAndMass(model_, data_, cfg_, ws, p, J_, r); s != Status::Ok) return fail(s);
    poiScaling(cfg_, *curve_of_[i], p, rate_divisor, r);
    // An active POI must have a finite mass, speed and scaling, or nothing is "safe".
    if (r.active && !(std::isfinite(r.reflected_mass) && std::isfinite(r.v_u) && std::isfinite(r.v_safe) &&
                      r.scaling >= 0.0 && r.scaling <= 1.0))
      return fail(Status::NonFinite);
    if (measured && r.active && r.v_safe > 0 && std::isfinite(r.v_safe))
      worst_measured = std::max(worst_measured, r.v_measured * rate_divisor / r.v_safe);
    if (r.scaling < s_min) {
      s_min = r.scaling;
      res.limiting_poi = static_cast<int>(i);
    }
  }
  // Protective stop: measured above the curve although the clock already runs as slowly as asked.
  const bool clock_slowed = !std::isnan(req.time_rate) &&
                            (req.time_rate <= s_min + 0.02 || req.time_rate <= cfg_.measured_rate_floor);
  if (!measured) stopping_ = false;
  else if (stopping_) stopping_ = worst_measured > cfg_.release_ratio;
  else stopping_ = clock_slowed && worst_measured > cfg_.stop_ratio;
  res.protective_stop = stopping_;
  if (stopping_) s_min = 0.0;
  res.scaling = s_min;
  res.safe_twist = s_min * req.twist;  // step 9: the same path, slower
  res.status = Status::Ok;
  return Status::Ok;
}

}  // namespace omniwbc
