#include "omniwbc/io/run_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"

namespace omniwbc::report {

namespace {

/// Closes and removes the temporary file, then throws naming errno's reason.
[[noreturn]] void failWrite(int fd, const std::string& tmp, const std::string& path) {
  const int e = errno;
  ::close(fd);
  ::unlink(tmp.c_str());
  throw WriteError(path, std::string("write failed: ") + std::strerror(e));
}

/// A metric that may be absent: its value, or JSON null.
nlohmann::json optionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, std::string("cannot create ") + tmp + ": " + std::strerror(errno));
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      failWrite(fd, tmp, path);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {  // NFS and friends report a full disk here
    const int e = errno;
    ::unlink(tmp.c_str());
    throw WriteError(path, std::string("write failed: ") + std::strerror(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw WriteError(path, std::string("cannot rename ") + tmp + " to it: " + std::strerror(e));
  }
}

std::string fileStem(const std::string& label) {
  std::string s;
  for (char c : label) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "run" : s;
}

nlohmann::json metricsJson(const RunRecord& run) {
  const SimMetrics& m = run.metrics;
  nlohmann::json j;
  j["stable"] = m.stable;
  j["completed"] = run.result.completed();
  j["end"] = toString(run.result.end);
  j["end_time_s"] = run.result.end_time;
  if (!run.result.message.empty()) j["message"] = run.result.message;
  j["final_position_error_m"] = m.final_position_error_m;
  j["final_orientation_error_rad"] = m.final_orientation_error_rad;
  j["max_position_error_m"] = m.max_position_error_m;
  j["rms_position_error_m"] = m.rms_position_error_m;
  j["max_orientation_error_rad"] = m.max_orientation_error_rad;
  j["overshoot_ratio"] = m.overshoot_ratio;
  j["settling_time_s"] = optionalJson(m.settling_time_s);
  j["oscillations"] = m.oscillations;
  j["max_abs_joint_torque_nm"] = m.max_abs_joint_torque_nm;
  j["final_speed"] = m.final_speed;
  j["base_travel_m"] = m.base_travel_m;
  j["base_velocity_tracking_rms"] = m.base_velocity_tracking_rms;
  j["arm_motion_after_trajectory_rad"] = m.arm_motion_after_trajectory_rad;
  j["max_posture_deviation_rad"] = m.max_posture_deviation_rad;
  j["disturbance_deflection_m"] = optionalJson(m.disturbance_deflection_m);
  j["safe_output_cycles"] = run.result.safe_output_cycles;
  j["stale_sensor_cycles"] = run.result.stale_sensor_cycles;  // faults: the safe output on stale measurements
  j["limit_flags"] = run.result.limits;
  j["velocity_limit_steps"] = run.result.velocity_clips;
  j["real_time_factor"] = m.real_time_factor;
  if (run.sim->scenario().safety.enabled) {
    j["min_safety_scaling"] = m.min_safety_scaling;
    j["min_time_rate"] = m.min_time_rate;
    j["time_within_threshold_s"] = m.time_within_threshold_s;
    j["max_poi_command_ratio"] = m.max_poi_command_ratio;
    j["max_poi_actual_ratio"] = m.max_poi_actual_ratio;
    // Per POI, while a person is within its threshold: plant steps above v_safe, and the largest ratios.
    nlohmann::json steps = nlohmann::json::object(), command = nlohmann::json::object(), actual = nlohmann::json::object();
    for (const SimMetrics::Poi& p : m.pois) {
      steps[p.name] = p.violation_steps;
      command[p.name] = p.max_command_ratio;
      actual[p.name] = p.max_actual_ratio;
    }
    j["safety_violation_steps"] = steps;
    j["safety_violation_steps_total"] = m.safety_violation_steps;
    j["safety_stop_cycles"] = run.result.safety_stop_cycles;
    j["poi_command_ratio"] = command;
    j["poi_actual_ratio"] = actual;
  }
  if (run.sim->scenario().controller.observer.detection) {
    j["collision_detected"] = m.collision_time_s.has_value();
    j["collision_time_s"] = optionalJson(m.collision_time_s);
    j["collision_link"] = m.collision_link;
    j["detection_delay_ms"] = optionalJson(m.detection_delay_ms);
    j["false_detection"] = m.false_detection;
    j["max_residual_ratio"] = run.result.max_residual_ratio;
    j["reaction"] = m.reaction;
    j["reaction_time_s"] = optionalJson(m.reaction_time_s);
    j["estimated_force_n"] = optionalJson(m.estimated_force_n);
  }
  if (!run.sim->scenario().obstacles.empty()) {  // contacts with the obstacles (docs/collision.md)
    j["contact_time_s"] = optionalJson(m.contact_time_s);
    j["contact_obstacle"] = m.contact_obstacle;
    j["contact_link"] = m.contact_link;
    j["peak_contact_force_n"] = m.peak_contact_force_n;
    j["transient_limit_n"] = optionalJson(m.transient_limit_n);
    j["peak_force_ratio"] = optionalJson(m.peak_force_ratio);
    j["contact_energy_j"] = m.contact_energy_j;
    j["time_to_rest_s"] = optionalJson(m.time_to_rest_s);
  }
  j["log"] = run.file_stem + ".csv";
  j["engine"] = run.engine;
  j["variant"] = run.sim->scenario().label();
  if (!run.frames.empty()) j["frames"] = run.frames;
  if (!run.video.empty()) j["video"] = run.video;
  return j;
}

nlohmann::json scenarioJson(const std::vector<RunRecord>& runs) {
  nlohmann::json j;
  const Scenario& s = runs.front().sim->scenario();
  j["scenario"] = s.name;
  j["source"] = s.source;
  j["description"] = s.description;
  std::vector<std::string> engines;
  for (const RunRecord& r : runs)
    if (std::find(engines.begin(), engines.end(), r.engine) == engines.end()) engines.push_back(r.engine);
  j["engine"] = engines.size() == 1 ? nlohmann::json(engines.front()) : nlohmann::json(engines);
  j["variants"] = nlohmann::json::object();
  for (const RunRecord& r : runs) j["variants"][r.label] = metricsJson(r);
  return j;
}

}  // namespace omniwbc::report
