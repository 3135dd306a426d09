#include "omniwbc/sim/sim_log.hpp"

#include <algorithm>
#include <cstring>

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

void SimLog::startRows(long planned_rows) {
  values.clear();
  stride = 1;
  steps_ = 0;
  // Reserved up to the bound (no reallocation within it), at most 2^20 rows up front.
  const long held = std::min(max_rows > 0 ? std::min(planned_rows, max_rows + 2) : planned_rows, 1L << 20);
  values.reserve(static_cast<std::size_t>(std::max(0L, held)) * static_cast<std::size_t>(width));
}

void SimLog::thin() {
  // Keep held rows 0, 2, 4, ...: the steps that are multiples of 2 stride.
  const std::size_t w = static_cast<std::size_t>(width);
  const std::size_t n = values.size() / w;
  std::size_t kept = 0;
  for (std::size_t r = 0; r < n; r += 2, ++kept)
    if (kept != r) std::memmove(&values[kept * w], &values[r * w], w * sizeof(double));
  values.resize(kept * w);
  stride *= 2;
}

void SimLog::append(const double* row) {
  if (steps_++ % stride != 0) return;
  values.insert(values.end(), row, row + width);
  if (max_rows > 0 && rows() > max_rows) thin();
}

void SimLog::appendLast(const double* row) {
  const int n = rows();
  if (n > 0 && values[static_cast<std::size_t>(n - 1) * width + t.at] == row[t.at]) return;
  values.insert(values.end(), row, row + width);
}

}  // namespace omniwbc
