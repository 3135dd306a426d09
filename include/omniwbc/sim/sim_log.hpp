#pragma once
// The simulator's record, one row per plant step, as named column blocks of
// one flat array (time, q, q-dot, torques, base and wheel commands, task-frame
// and desired poses, errors, the external wrench, status).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace omniwbc {

struct SimLog {
  /// Column blocks: first column and width.
  struct Block {
    int at = 0, size = 0;
  };
  Block t, q, qd, tau, base_cmd, base_twist_cmd, wheel_cmd, pose_p, pose_q, desired_p, desired_q, error, error_rate,
      wrench, limits, safe;
  /// With the Safe Motion Unit: {safety_scaling, time_rate}, then per POI
  /// {mass, v_safe, v_desired, v_command, v_actual, distance, active} (kPoiColumns).
  Block safety, poi;
  static constexpr int kPoiColumns = 7;
  int width = 0;
  std::vector<std::string> names;  ///< one per column
  std::vector<double> values;      ///< rows x width

  /// Lays out the columns for nv coordinates (the names of joints) and n_w wheels.
  void layout(const std::vector<std::string>& joint_names, int n_wheels, const std::vector<std::string>& poi_names = {});
  int rows() const { return width == 0 ? 0 : static_cast<int>(values.size()) / width; }
  double* addRow();
  double at(int row, const Block& b, int i = 0) const { return values[static_cast<std::size_t>(row) * width + b.at + i]; }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(int row, const Block& b, int first = 0) const {
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(&values[static_cast<std::size_t>(row) * width + b.at + first]);
  }
  Eigen::Map<const Eigen::VectorXd> block(int row, const Block& b) const {
    return {&values[static_cast<std::size_t>(row) * width + b.at], b.size};
  }
};

}  // namespace omniwbc
