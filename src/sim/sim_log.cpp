#include "omniwbc/sim/sim_log.hpp"

namespace omniwbc {

void SimLog::layout(const std::vector<std::string>& joint_names, int n_wheels, const std::vector<std::string>& poi_names,
                    bool collision_columns) {
  names.clear();
  values.clear();
  width = 0;
  auto add = [&](Block& b, const std::vector<std::string>& cols) {
    b.at = width;
    b.size = static_cast<int>(cols.size());
    width += b.size;
    names.insert(names.end(), cols.begin(), cols.end());
  };
  auto each = [&](const std::string& prefix, const std::vector<std::string>& suffixes) {
    std::vector<std::string> out;
    for (const auto& s : suffixes) out.push_back(prefix + s);
    return out;
  };
  std::vector<std::string> wheels;
  for (int i = 0; i < n_wheels; ++i) wheels.push_back(std::to_string(i));
  const std::vector<std::string> xyz{"x", "y", "z"}, quat{"qw", "qx", "qy", "qz"}, vxyz{"x", "y", "phi"},
      twist{"vx", "vy", "wz"}, six{"x", "y", "z", "rx", "ry", "rz"}, wrench6{"fx", "fy", "fz", "mx", "my", "mz"};
  add(t, {"t"});
  add(q, each("q_", joint_names));
  add(qd, each("qd_", joint_names));
  add(tau, each("tau_", joint_names));
  add(base_cmd, each("base_cmd_", vxyz));
  add(base_twist_cmd, each("base_twist_cmd_", twist));
  add(wheel_cmd, each("wheel_cmd_", wheels));
  add(pose_p, each("pose_", xyz));
  add(pose_q, each("pose_", quat));
  add(desired_p, each("desired_", xyz));
  add(desired_q, each("desired_", quat));
  add(error, each("error_", six));
  add(error_rate, each("error_rate_", six));
  add(wrench, each("wrench_", wrench6));
  add(limits, {"limit_flags"});
  add(safe, {"safe_output"});
  add(safety, poi_names.empty() ? std::vector<std::string>{}
                                 : std::vector<std::string>(kSafetyColumnNames.begin(), kSafetyColumnNames.end()));
  std::vector<std::string> poi_cols;
  for (const auto& n : poi_names)
    for (const char* c : kPoiColumnSuffixes) poi_cols.push_back("poi_" + n + c);
  add(poi, poi_cols);
  add(collision, collision_columns ? std::vector<std::string>(kCollisionNames.begin(), kCollisionNames.end())
                                   : std::vector<std::string>{});
}

double* SimLog::addRow() {
  values.resize(values.size() + static_cast<std::size_t>(width), 0.0);
  return &values[values.size() - static_cast<std::size_t>(width)];
}

}  // namespace omniwbc
