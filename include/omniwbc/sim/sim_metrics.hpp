#pragma once
// Figures of merit of one simulated run (docs/simulator.md defines each).
#include <optional>
#include <string>
#include <vector>

namespace omniwbc {

struct SimMetrics {
  bool stable = false;                      ///< completed, no safe output, at rest at the end
  double final_position_error_m = 0;
  double final_orientation_error_rad = 0;
  double max_position_error_m = 0;
  double rms_position_error_m = 0;
  double max_orientation_error_rad = 0;
  double overshoot_ratio = 0;               ///< past the goal along the motion, / its length
  std::optional<double> settling_time_s;    ///< after the last leg ends; none = never settles
  int oscillations = 0;                     ///< sign changes of the error along the motion, after the last leg
  double max_abs_joint_torque_nm = 0;       ///< arm joints, as applied
  double final_speed = 0;                   ///< max |q-dot_i| over the last 0.5 s
  double base_travel_m = 0;                 ///< |(x, y)| of the base, end - start
  double base_velocity_tracking_rms = 0;    ///< rms of base command - achieved base rates (m/s, rad/s)
  double arm_motion_after_trajectory_rad = 0;  ///< max |q_a(T) - q_a(end of the last leg)|
  double max_posture_deviation_rad = 0;     ///< max over time of max_i |q_a,i - q_a,i(0)|
  std::optional<double> disturbance_deflection_m;  ///< mean error over the last half of the push plateau
  double real_time_factor = 0;              ///< simulated s per wall s
  // With the Safe Motion Unit (safety section):
  double min_safety_scaling = 1;            ///< smallest s requested
  double min_time_rate = 1;                 ///< slowest the set point's clock ran
  double time_within_threshold_s = 0;       ///< how long some person was within the threshold of some POI
  /// While a person is within the threshold of a POI: the largest ratio of its
  /// speed along u to its safe speed, as commanded (relaxed set point) and as achieved.
  double max_poi_command_ratio = 0, max_poi_actual_ratio = 0;
  /// Per POI (the scenario's order), while a person is within its threshold.
  struct Poi {
    std::string name;
    double max_command_ratio = 0, max_actual_ratio = 0;
    long violation_steps = 0;  ///< plant steps with the achieved speed above v_safe
  };
  std::vector<Poi> pois;
  long safety_violation_steps = 0;  ///< the sum over the POIs
  // With collision detection (controller.observer.detection):
  std::optional<double> collision_time_s;     ///< the first detection
  std::string collision_link;                 ///< the link it was isolated to
  /// From the start of the first unexpected disturbance (disturbances[].expected: false) to its detection.
  std::optional<double> detection_delay_ms;
  bool false_detection = false;               ///< detected with no unexpected disturbance before it
  std::string reaction;                       ///< the reaction that ran: none, stop, reflex, retract
  std::optional<double> reaction_time_s;      ///< when it started
  /// |f-hat| at the detection: the estimated external force at the task frame, N
  std::optional<double> estimated_force_n;
  // With obstacles (MuJoCo): the first contact, its obstacle, the peak total
  // normal force against the obstacle's transient limit, the energy the robot
  // put into it and the time from the first contact until the robot is at rest
  // (every coordinate below 0.01 m/s or rad/s to the end of the run).
  std::optional<double> contact_time_s;
  std::string contact_obstacle, contact_link;  ///< the obstacle and the robot's body first in contact
  double peak_contact_force_n = 0;
  std::optional<double> transient_limit_n, peak_force_ratio;
  double contact_energy_j = 0;
  std::optional<double> time_to_rest_s;
};

}  // namespace omniwbc
