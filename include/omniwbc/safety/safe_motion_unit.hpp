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
  /// threshold: the slow-down starts at threshold + approach_speed / max_rate_change.
  double approach_speed = 1.6;      ///< m/s, the walking speed of ISO 13855
  double max_rate_change = 2.0;     ///< 1/s, of the trajectory's TimeScaling
  int reference_frame = -1;         ///< frame of the desired twist; -1: the tool (V when only the base moves)
  /// The share of v_safe the scaling aims at (1 = the curve itself, the thesis).
  /// Below 1 it leaves room for the controller's tracking error (docs/safety.md).
  double speed_margin = 1.0;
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
};

struct PoiReport {
  SmuRow row = SmuRow::ArmPoiBothMove;
  double reflected_mass = 0;  ///< kg, along u (eq. 2.83); 0 for no SMU
  double v_safe = 0;          ///< m/s from the POI's safety curve
  double v_u = 0;             ///< m/s, the desired POI speed along u (eq. 2.82), absolute
  double scaling = 1;         ///< min(1, v_safe / v_u) when active
  double distance = 0;        ///< m, to the nearest person (inf without people)
  bool active = false;        ///< the person is within threshold + look-ahead (with hysteresis)
  bool within_threshold = false;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), direction = Vec3::Zero();  ///< in S
  Status status = Status::Ok;
};

struct SafetyResponse {
  Status status = Status::Ok;
  double scaling = 1;             ///< s in [0, 1] for TimeScaling (0 on bad input: stop)
  Vec6 safe_twist = Vec6::Zero(); ///< s * twist
  int limiting_poi = -1;          ///< the most conservative active POI, -1 if none limits
  std::vector<PoiReport> pois;    ///< one per POI (sized at construction)
};

class SafeMotionUnit {
 public:
  /// Throws omniwbc::Error for a POI on an unknown body, a zero direction or
  /// a POI with no safety curve for its primitive and region.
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
  Eigen::VectorXd qd_;
  std::vector<bool> was_active_;
};

}  // namespace omniwbc
