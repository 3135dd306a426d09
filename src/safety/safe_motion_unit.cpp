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

Status SafeMotionUnit::evaluate(const SafetyRequest& req, SafetyResponse& res) noexcept {
  res.scaling = 0.0;  // the safe answer until the evaluation succeeds: stop
  res.safe_twist.setZero();
  res.limiting_poi = -1;
  auto fail = [&](Status s) {
    res.status = s;
    return s;
  };
  if (res.pois.size() != pois_.size() || req.q.size() != model_.nv) return fail(Status::InvalidSize);
  if (!req.q.allFinite() || !req.twist.allFinite() || !req.humans.allFinite()) return fail(Status::NonFinite);
  const bool base_given = req.moving == Bodies::Whole && req.base_rates.allFinite();
  if (model_.n_base == 0 && req.moving != Bodies::Arm) return fail(Status::InvalidSize);
  const int frame = cfg_.reference_frame >= 0 ? cfg_.reference_frame
                    : req.moving == Bodies::Base ? model_.vehicle_frame
                                                 : model_.tool_frame;
  qd_.setZero();
  // Step 2: the joint rates of the desired twist (minimum kinetic energy: J-bar),
  // then each POI's velocity from its own Jacobian.
  // Kinematics and M only (no velocities: the SMU works on desired rates).
  if (Status s = crba(model_, data_, req.q); s != Status::Ok) return fail(s);
  if (Status s = frameJacobian(model_, data_, frame, data_.J); s != Status::Ok) return fail(s);
  TaskSpace& moving = base_given              ? ts_arm_
                      : req.moving == Bodies::Base ? ts_base_
                      : req.moving == Bodies::Arm  ? ts_arm_
                                                   : ts_whole_;
  TaskSpaceOptions opt;
  opt.with_mu = false;
  opt.with_nullspace = false;
  if (computeTaskSpace(model_, data_, frame, data_.J, moving, opt) != Status::Ok) {
    opt.damping = 1e-3;  // near a singularity: the robust mode keeps the mapping bounded
    if (Status s = computeTaskSpace(model_, data_, frame, data_.J, moving, opt); s != Status::Ok) return fail(s);
  }
  if (base_given) {
    // The base as the set point moves it; the arm makes up the rest of the twist.
    qd_.head<3>() = req.base_rates;
    const Vec6 rest = req.twist - data_.J.leftCols<3>() * req.base_rates;
    qd_.segment(moving.offset, moving.n).noalias() = moving.Jbar * rest;
  } else {
    qd_.segment(moving.offset, moving.n).noalias() = moving.Jbar * req.twist;
  }
  bool factored[3] = {false, false, false};  // base, arm, whole
  factored[&moving == &ts_base_ ? 0 : &moving == &ts_arm_ ? 1 : 2] = true;
  double s_min = 1.0;
  const double on = cfg_.distance_threshold + cfg_.lookahead();
  for (std::size_t i = 0; i < pois_.size(); ++i) {
    const PointOfInterest& p = pois_[i];
    PoiReport& r = res.pois[i];
    r = PoiReport{};
    r.row = smuRow(model_, p.body, req.moving);
    r.position = data_.oMi[p.body].act(p.point);
    double d = std::numeric_limits<double>::infinity();
    for (Eigen::Index h = 0; h < req.humans.cols(); ++h)
      d = std::min(d, (req.humans.col(h).head<2>() - r.position.head<2>()).norm());
    r.distance = d;
    r.within_threshold = d < cfg_.distance_threshold;
    r.active = was_active_[i] ? d < on + cfg_.hysteresis : d < on;
    was_active_[i] = r.active;
    if (r.row == SmuRow::VehiclePoiArmMoves) continue;  // no SMU: the point does not move
    if (Status s = pointJacobian(model_, data_, p.body, p.point, J_); s != Status::Ok) return fail(s);
    r.velocity = J_.topRows<3>() * qd_;
    const double speed = r.velocity.norm();
    r.direction = p.along_motion ? (speed > 1e-12 ? Vec3(r.velocity / speed) : Vec3(data_.oMi[p.body].R.col(0)))
                                 : Vec3(data_.oMi[p.body].R * p.direction);
    // Steps 3-4: the reflected mass along u with the row's M and J (Table 2.1).
    const Bodies sel = smuSelection(r.row);
    const int k = sel == Bodies::Base ? 0 : sel == Bodies::Arm ? 1 : 2;
    TaskSpace& ts = k == 0 ? ts_base_ : k == 1 ? ts_arm_ : ts_whole_;
    if (!factored[k]) {
      if (Status s = factorSelectionInertia(model_, data_, ts); s != Status::Ok) return fail(s);
      factored[k] = true;
    }
    r.status = reflectedMassFactored(ts, J_, r.direction, r.reflected_mass);
    // Step 5: the safe speed of that mass (a direction the bodies cannot move the
    // point in has no mass along it and no speed either).
    r.v_safe = r.status == Status::Ok ? curve_of_[i]->speed(r.reflected_mass) : std::numeric_limits<double>::infinity();
    r.v_u = std::abs(r.velocity.dot(r.direction));  // eq. 2.82
    // Steps 6-8: the scaling that brings this POI under its limit.
    const double target = cfg_.speed_margin * r.v_safe;
    if (r.active && r.v_u > target) r.scaling = target / r.v_u;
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
