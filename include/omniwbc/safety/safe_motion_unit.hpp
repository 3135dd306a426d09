#pragma once
// The generalized Safe Motion Unit (sections 2.6.2, 3.4, Algorithm 1) over a
// list of points of interest, middleware-free, as the service of thesis 3.5.2:
// request (configuration, desired twist, moving bodies, human positions) ->
// response (speed scaling s in [0, 1] for the trajectory's time law, the safe
// twist, and per POI the reflected mass, the safe speed, the speed along u and
// whether it is active). Built once (may throw); evaluate() is allocation-free
// and exception-free.
#include <limits>
#include <vector>

#include "omniwbc/core/status.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/safety/safety_curves.hpp"

namespace omniwbc {

/// Table 2.1: which mass matrix and Jacobian a POI uses.
enum class SmuRow {
  VehiclePoiVehicleMoves,  ///< M_v + M_a,up, J_v
  VehiclePoiArmMoves,      ///< no SMU: the base point does not move
  VehiclePoiBothMove,      ///< M_v + M_a,up, J_v
  ArmPoiArmMoves,          ///< M_a, J_a
  ArmPoiVehicleMoves,      ///< the whole robot moving as one body with the base: base block of M, J_v
  ArmPoiBothMove,          ///< M and J_b of the whole body
};
const char* toString(SmuRow row) noexcept;
/// The row for a POI on `body` while `moving` moves.
SmuRow smuRow(const Model& model, int body, Bodies moving) noexcept;
/// The selection whose M block and Jacobian columns the row uses (no SMU: Base, unused).
Bodies smuSelection(SmuRow row) noexcept;

struct SafetyConfig {
  double distance_threshold = 1.0;  ///< m, thesis 5.3: the limits apply within this distance
  double hysteresis = 0.2;          ///< m: a POI stays active until the person is this much further away
  /// Look-ahead so the speed is under the limit when the person reaches the
  /// threshold: the slow-down starts at threshold + (approach_speed + the POI's
  /// own speed) / max_rate_change.
  double approach_speed = 1.6;      ///< m/s, the walking speed of ISO 13855
  double max_rate_change = 2.0;     ///< 1/s, of the trajectory's TimeScaling
  int reference_frame = -1;         ///< frame of the desired twist; -1: the tool (V when only the base moves)
  /// The share of v_safe the scaling aims at (1 = the curve itself, the thesis).
  /// Below 1 it leaves room for the controller's tracking error (docs/safety.md).
  double speed_margin = 1.0;
  /// m/s: an `along_motion` POI slower than this (predicted and measured) has no
  /// direction of its own; u is then the direction of its largest reflected mass
  /// (the worst case), not the direction of a velocity that is mostly noise.
  double still_speed = 0.02;
  /// Floor of SafetyRequest::time_rate when a measured speed is referred to the
  /// nominal twist (v_measured / max(rate, measured_rate_floor)).
  double measured_rate_floor = 0.05;
  /// Use SafetyRequest::measured_rates when given (false: the prediction alone, as the thesis).
  bool use_measured = true;
  /// Protective stop (SafetyResponse::protective_stop): an active POI measured
  /// above stop_ratio v_safe while the clock already runs no faster than the
  /// unit asks: the motion is not the set point's (the self-motion of a posture
  /// task that winds up), so slowing the clock cannot remove it. It holds until
  /// every active POI is measured below release_ratio v_safe.
  double stop_ratio = 0.9;
  double release_ratio = 0.3;
  double lookahead() const { return max_rate_change > 0 ? approach_speed / max_rate_change : 0.0; }
};

struct SafetyRequest {
  Eigen::VectorXd q;                    ///< nv
  Vec6 twist = Vec6::Zero();            ///< desired [v; omega] of the reference frame, in S
  Bodies moving = Bodies::Whole;        ///< which bodies the motion moves
  Eigen::Matrix3Xd humans;              ///< human positions in S (the distance is taken in the plane)
  /// Optional (NaN = none), whole-body motion only: the base rates the set
  /// point asks for (a posture task that moves the base along, e.g.
  /// Controller::baseReferenceRate). The joint rates are then these base rates
  /// and the arm rates that make up the rest of the twist (J-bar of the arm);
  /// without them, J-bar twist of the whole body (minimum kinetic energy).
  Eigen::Vector3d base_rates = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Optional (empty = none; a NaN or Inf entry: NonFinite, scaling 0): the measured joint rates (nv). Each
  /// POI's speed is then the larger of the predicted one and the measured one
  /// referred to the nominal twist (divided by time_rate): the conservative
  /// bound where the controller's split cannot be predicted (docs/safety.md).
  Eigen::VectorXd measured_rates;
  /// The rate at which the set point's clock runs now (TimeScaling::rate(); the
  /// measured rates are the response to twist * time_rate). NaN = 1: the twist
  /// is what the robot is asked for now.
  double time_rate = std::numeric_limits<double>::quiet_NaN();
};

struct PoiReport {
  SmuRow row = SmuRow::ArmPoiBothMove;
  double reflected_mass = 0;  ///< kg, along u (eq. 2.83); 0 for no SMU
  double v_safe = 0;          ///< m/s from the POI's safety curve
  double v_u = 0;             ///< m/s, the POI speed along u (eq. 2.82) at the nominal twist: max(v_predicted, v_measured)
  double v_predicted = 0;     ///< m/s, along u, of the predicted joint rates at the nominal twist
  double v_measured = 0;      ///< m/s, along u, of the measured rates referred to the nominal twist (0 without them)
  double scaling = 1;         ///< min(1, v_safe / v_u) when active
  double distance = 0;        ///< m, to the nearest person (inf without people)
  double lookahead = 0;       ///< m beyond the threshold where it activates: (approach_speed + its speed now) / max_rate_change
  bool active = false;        ///< the person is within threshold + lookahead (with hysteresis)
  bool within_threshold = false;
  /// In S: the position, the predicted velocity (nominal twist), the measured
  /// velocity (as measured, not referred to the nominal twist; 0 without it) and u.
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), measured_velocity = Vec3::Zero(), direction = Vec3::Zero();
  bool worst_case_direction = false;  ///< along_motion POI too slow to have a direction: u of the largest mass
  Status status = Status::Ok;
};

struct SafetyResponse {
  Status status = Status::Ok;
  double scaling = 1;             ///< s in [0, 1] for TimeScaling (0 on bad input: stop)
  Vec6 safe_twist = Vec6::Zero(); ///< s * twist
  int limiting_poi = -1;          ///< the most conservative active POI, -1 if none limits
  /// Stop the robot (not only the path): see SafetyConfig::stop_ratio. Needs measured rates.
  bool protective_stop = false;
  std::vector<PoiReport> pois;    ///< one per POI (sized at construction)
};

class SafeMotionUnit {
 public:
  /// Throws omniwbc::Error for a POI on an unknown body, a zero direction,
  /// a POI with no safety curve for its primitive and region, or a model with
  /// wheel joints (withWheelJoints, n_base = 7: build the unit on the planar-base model).
  SafeMotionUnit(ModelPtr model, std::vector<PointOfInterest> pois, SafetyCurveSet curves, SafetyConfig config = {});

  /// Algorithm 1. Bad input (wrong size, NaN) gives status != Ok and scaling 0.
  Status evaluate(const SafetyRequest& request, SafetyResponse& response) noexcept;
  /// A response sized for this unit (allocate once, reuse).
  SafetyResponse makeResponse() const;
  /// Forget the hysteresis state.
  void reset() noexcept;

  const std::vector<PointOfInterest>& pois() const noexcept { return pois_; }
  const SafetyConfig& config() const noexcept { return cfg_; }

 private:
  SafeMotionUnit(const Model& model, ModelPtr owner, std::vector<PointOfInterest> pois, SafetyCurveSet curves,
                 SafetyConfig config);
  ModelPtr owner_;
  const Model& model_;
  std::vector<PointOfInterest> pois_;
  SafetyCurveSet curves_;
  std::vector<const SafetyCurve*> curve_of_;
  SafetyConfig cfg_;
  Data data_;
  TaskSpace ts_base_, ts_arm_, ts_whole_;
  Matrix6X J_;
  Eigen::VectorXd qd_, qd_measured_;
  std::vector<bool> was_active_;
  bool stopping_ = false;
};

}  // namespace omniwbc
