#pragma once
// The simulator's record, one row per plant step, as named column blocks of
// one flat array (time, q, q-dot, torques, base and wheel commands, task-frame
// and desired poses, errors, the external wrench, status). Bounded for long
// runs (docs/simulator.md "Long runs"): past max_rows rows it keeps every 2nd
// row, then every 4th, ... so memory does not grow with the duration.
#include <array>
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
  /// With the Safe Motion Unit: `safety` holds the SafetyColumn columns, then
  /// `poi` the PoiColumn columns of each POI in turn (kPoiColumns per POI).
  Block safety, poi;
  /// With collision detection or obstacles: the estimated external wrench at the
  /// task frame (6, S), the residual ratio, collision (0/1), reaction active
  /// (0/1) and the engine's contact force on the obstacles (N); kCollisionNames.
  Block collision;
  static constexpr std::array<const char*, 10> kCollisionNames{
      "wrench_hat_fx", "wrench_hat_fy", "wrench_hat_fz", "wrench_hat_mx", "wrench_hat_my", "wrench_hat_mz",
      "residual_ratio", "collision", "reaction", "contact_force"};

  /// The columns of `safety`.
  enum class SafetyColumn : int {
    Scaling,   ///< the scaling s the Safe Motion Unit requests
    TimeRate,  ///< the rate of the set point's clock
    Count
  };
  static constexpr int kSafetyColumns = static_cast<int>(SafetyColumn::Count);
  /// CSV name per SafetyColumn.
  static constexpr std::array<const char*, kSafetyColumns> kSafetyColumnNames{"safety_scaling", "time_rate"};

  /// The columns of one POI in `poi`, in this order.
  enum class PoiColumn : int {
    Mass,      ///< reflected mass along u [kg]
    VSafe,     ///< safe speed along u [m/s] (0 when unlimited)
    VDesired,  ///< speed along u at the nominal time law
    VCommand,  ///< speed along u the relaxed time law asks for
    VActual,   ///< achieved speed along u
    Distance,  ///< distance to the nearest person [m] (1e9 when none)
    State,     ///< a PoiState code
    Count
  };
  static constexpr int kPoiColumns = static_cast<int>(PoiColumn::Count);
  /// CSV name suffix per PoiColumn (the column is "poi_" + POI name + suffix).
  static constexpr std::array<const char*, kPoiColumns> kPoiColumnSuffixes{
      "_mass", "_v_safe", "_v_desired", "_v_command", "_v_actual", "_distance", "_active"};

  /// What PoiColumn::State records: whether a person activates the POI, and
  /// whether one is within its threshold (the hard limit).
  enum class PoiState : int { Inactive = 0, Active = 1, WithinThreshold = 2 };
  /// The value stored for a state.
  static constexpr double poiStateCode(PoiState s) { return static_cast<double>(static_cast<int>(s)); }
  /// The lowest stored value read as state s (halfway from the code below).
  static constexpr double poiStateFloor(PoiState s) { return poiStateCode(s) - 0.5; }
  /// The state of a stored value: the nearest code.
  static constexpr PoiState poiStateOf(double v) {
    if (v >= poiStateFloor(PoiState::WithinThreshold)) return PoiState::WithinThreshold;
    if (v >= poiStateFloor(PoiState::Active)) return PoiState::Active;
    return PoiState::Inactive;
  }

  int width = 0;
  std::vector<std::string> names;  ///< one per column
  std::vector<double> values;      ///< rows x width

  /// Lays out the columns for nv coordinates (the names of joints) and n_w wheels.
  void layout(const std::vector<std::string>& joint_names, int n_wheels, const std::vector<std::string>& poi_names = {},
              bool collision_columns = false);
  int rows() const { return width == 0 ? 0 : static_cast<int>(values.size()) / width; }

  /// The bound: at most max_rows + 1 rows are held (0: no bound); `stride` plant
  /// steps lie between two held rows (1 until the first thinning).
  long max_rows = 0;
  long stride = 1;
  /// Empties the rows for a new run of about `planned_rows` steps (reserved up to the bound).
  void startRows(long planned_rows);
  /// The next plant step's row (width values): held if its step is a multiple
  /// of `stride`; past max_rows, every other held row is dropped and the stride doubles.
  void append(const double* row);
  /// The run's last row, held in any case (the last step of a run is always in the log).
  void appendLast(const double* row);
  double at(int row, const Block& b, int i = 0) const { return values[static_cast<std::size_t>(row) * width + b.at + i]; }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(int row, const Block& b, int first = 0) const {
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(&values[static_cast<std::size_t>(row) * width + b.at + first]);
  }
  Eigen::Map<const Eigen::VectorXd> block(int row, const Block& b) const {
    return {&values[static_cast<std::size_t>(row) * width + b.at], b.size};
  }

  /// The number of POIs recorded (0 without the Safe Motion Unit).
  int poiCount() const { return poi.size / kPoiColumns; }
  /// The index in a row (0-based) of a column of `safety`.
  int safetyColumn(SafetyColumn c) const { return safety.at + static_cast<int>(c); }
  /// The index in a row (0-based) of column c of POI poi_index.
  int poiColumn(int poi_index, PoiColumn c) const { return poi.at + kPoiColumns * poi_index + static_cast<int>(c); }
  double safetyValue(int row, SafetyColumn c) const { return values[static_cast<std::size_t>(row) * width + safetyColumn(c)]; }
  /// Column c of POI poi_index at a row (the member `poi` is the block, hence the name).
  double poiValue(int row, int poi_index, PoiColumn c) const {
    return values[static_cast<std::size_t>(row) * width + poiColumn(poi_index, c)];
  }
  PoiState poiState(int row, int poi_index) const { return poiStateOf(poiValue(row, poi_index, PoiColumn::State)); }

 private:
  void thin();
  long steps_ = 0;  // rows offered to append() since startRows()
};

}  // namespace omniwbc
