#pragma once
// Sweeps and Monte Carlo studies (docs/sweeps.md): the parameters a scenario
// file varies, how each run's values are drawn, and the figures kept per run.
//
// A study is a grid (the product of every `values` list) times `samples`
// random draws of the distributions. Run i is grid point i / samples, draw
// i % samples; its values come from a random stream seeded by (seed, draw)
// alone (the same draws at every grid point: common random numbers), so any
// machine, shard or thread order gives the same run i.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace omniwbc {

/// How one parameter (or a group of them, for a joint normal) is chosen.
struct SweepDistribution {
  enum class Kind {
    Fixed,            ///< value
    Values,           ///< one of values: a grid axis
    Uniform,          ///< in [low, high]
    Normal,           ///< mean, stddev
    TruncatedNormal,  ///< mean, stddev, kept within [low, high]
    JointNormal,      ///< mean + L z, z ~ N(0, I): a covariance L L^T (e.g. an identification's)
  } kind = Kind::Fixed;
  double value = 0, low = 0, high = 0, mean = 0, stddev = 0;
  std::vector<double> values;
  Eigen::VectorXd joint_mean;  ///< JointNormal
  Eigen::MatrixXd joint_chol;  ///< JointNormal: lower triangular L
  double quantum = 0;          ///< > 0: every draw rounded to a multiple of it (e.g. delays of whole steps)
  /// Columns this parameter fills: 1, or the size of joint_mean.
  int width() const { return kind == Kind::JointNormal ? static_cast<int>(joint_mean.size()) : 1; }
};

/// One varied parameter: a name (the column in runs.csv) and where it goes in
/// the scenario file (a path like controller.stiffness[0], or several that
/// take the same value); a JointNormal has one name and path per component.
struct SweepParameter {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> paths;  ///< per column, the fields it sets
  SweepDistribution distribution;
};

/// When a run counts as a success: it completed, is stable (docs/simulator.md)
/// and ends within these tolerances, with no step above a safe speed.
struct SweepTolerance {
  double final_position_m = 1e-3;
  double final_orientation_rad = 1e-2;
  long safety_violation_steps = 0;
};

struct SweepSpec {
  long samples = 1;          ///< random draws per grid point
  std::uint64_t seed = 1;
  std::vector<SweepParameter> parameters;
  SweepTolerance tolerance;
  std::string engine;        ///< "builtin", "mujoco" or "" (builtin): the default of omniwbc sweep --engine
  /// Grid points: the product of the sizes of every Values parameter.
  long gridSize() const;
  long runs() const;
  /// Every column name, in order.
  std::vector<std::string> columns() const;
  std::vector<std::vector<std::string>> paths() const;
};

/// One run of a study: its index, the seed of its random stream and the
/// value of every column (SweepSpec::columns order).
struct SweepRun {
  long index = 0;
  std::uint64_t seed = 0;
  std::vector<double> values;
};

/// The smallest and largest k with k * quantum in [low, high] (a bounded kind with a quantum).
long quantumLow(const SweepDistribution& d);
long quantumHigh(const SweepDistribution& d);

/// Run `index` (0 <= index < spec.runs()); throws omniwbc::Error otherwise.
SweepRun drawRun(const SweepSpec& spec, long index);

/// The runs of shard k of n (0 <= k < n): the indices i with i % n == k.
std::vector<long> shardIndices(long runs, long k, long n);

/// A small portable generator (splitmix64 seeding xoshiro256**), so a stream
/// is the same with every standard library; uniform() in [0, 1), normal() by
/// Box-Muller.
class SweepRandom {
 public:
  explicit SweepRandom(std::uint64_t seed);
  std::uint64_t next();
  double uniform();
  double normal();

 private:
  std::uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

/// The figures of one run kept in runs.csv (after the run's index, seed and
/// parameter values): how it ended, whether it is a success, and the metrics
/// named by sweepMetricNames() (NaN where a metric does not apply, e.g. a
/// settling time for a run that never settles). No wall-clock figure: a run's
/// row is the same on every machine and shard.
struct SweepOutcome {
  SweepRun run;
  std::string end;      ///< completed, diverged, controller_fault, start_refused, model_fault, refused
  bool success = false;
  std::vector<double> metrics;
  std::string message;  ///< why it did not complete ("" when it did)
};

/// The metric columns of runs.csv, in order.
const std::vector<std::string>& sweepMetricNames();

/// Spearman's rank correlation of two equally long series (average ranks for
/// ties); 0 when either is constant or shorter than 3.
double rankCorrelation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace omniwbc
