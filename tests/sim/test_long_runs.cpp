// Issue 17 item 4, long runs: the simulator's in-memory log is bounded (thinned
// past its budget), the metrics are computed online from every plant step, and
// the CSV log streams as the run goes. Checked against what the full log says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omniwbc/io/csv_log.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Scenario scenarioOf(const std::string& file, int variant = 0) {
  return loadScenarios(test::sourcePath(file)).at(static_cast<std::size_t>(variant));
}

double angleOf(const Eigen::Vector3d& two_eps) { return 2.0 * std::asin(std::min(1.0, 0.5 * two_eps.norm())); }

/// The metrics a user would read off the whole log in one pass after the run
/// (independent of MetricsAccumulator: straight from the definitions of docs/simulator.md).
struct Batch {
  double max_e = 0, rms_e = 0, final_e = 0, max_eo = 0, max_tau = 0, final_speed = 0, posture = 0, travel = 0;
  double deflection = -1, min_scaling = 1, within = 0;
};

Batch batchOf(const SimLog& log, const Model& model, const Scenario& sc) {
  Batch b;
  const int n = log.rows();
  const double t_end = log.at(n - 1, log.t);
  double sq = 0;
  for (int r = 0; r < n; ++r) {
    const double e = log.vec<3>(r, log.error).norm();
    b.max_e = std::max(b.max_e, e);
    sq += e * e;
    b.max_eo = std::max(b.max_eo, angleOf(log.vec<3>(r, log.error, 3)));
    for (int j = model.n_base; j < model.nv; ++j) b.max_tau = std::max(b.max_tau, std::abs(log.at(r, log.tau, j)));
    if (log.at(r, log.t) >= t_end - 0.5) b.final_speed = std::max(b.final_speed, log.block(r, log.qd).cwiseAbs().maxCoeff());
    const int na = model.armDofs();
    b.posture = std::max(b.posture, (log.block(r, log.q).tail(na) - log.block(0, log.q).tail(na)).cwiseAbs().maxCoeff());
    if (log.safety.size > 0) {
      b.min_scaling = std::min(b.min_scaling, log.safetyValue(r, SimLog::SafetyColumn::Scaling));
      bool near = false;
      for (int i = 0; i < log.poiCount(); ++i) near = near || log.poiState(r, i) == SimLog::PoiState::WithinThreshold;
      if (near) b.within += sc.plant.dt;
    }
  }
  b.rms_e = std::sqrt(sq / n);
  b.final_e = log.vec<3>(n - 1, log.error).norm();
  if (model.n_base > 0) b.travel = (log.vec<2>(n - 1, log.q) - log.vec<2>(0, log.q)).norm();
  for (const WrenchProfile& w : sc.disturbances) {
    const double a = w.start + w.ramp, e = std::min(w.end - w.ramp, t_end);
    if (!(e > a)) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (int r = 0; r < n; ++r)
      if (log.at(r, log.t) >= 0.5 * (a + e) && log.at(r, log.t) <= e) {
        sum += log.vec<3>(r, log.error);
        ++count;
      }
    if (count > 0) b.deflection = (sum / count).norm();
    break;
  }
  return b;
}

void expectSame(const SimMetrics& a, const SimMetrics& b) {
  EXPECT_EQ(a.max_position_error_m, b.max_position_error_m);
  EXPECT_EQ(a.rms_position_error_m, b.rms_position_error_m);
  EXPECT_EQ(a.final_position_error_m, b.final_position_error_m);
  EXPECT_EQ(a.overshoot_ratio, b.overshoot_ratio);
  EXPECT_EQ(a.settling_time_s, b.settling_time_s);
  EXPECT_EQ(a.oscillations, b.oscillations);
  EXPECT_EQ(a.final_speed, b.final_speed);
  EXPECT_EQ(a.arm_motion_after_trajectory_rad, b.arm_motion_after_trajectory_rad);
  EXPECT_EQ(a.base_velocity_tracking_rms, b.base_velocity_tracking_rms);
  EXPECT_EQ(a.disturbance_deflection_m, b.disturbance_deflection_m);
  EXPECT_EQ(a.min_safety_scaling, b.min_safety_scaling);
  EXPECT_EQ(a.safety_violation_steps, b.safety_violation_steps);
  EXPECT_EQ(a.max_poi_actual_ratio, b.max_poi_actual_ratio);
}

// The online metrics equal the one-pass definitions over the full log, for a
// run with a trajectory, a push (deflection window) and a moving base, and one
// with the Safe Motion Unit; with a log budget of a few rows the in-memory log is
// thinned to it and the metrics do not change by a bit.
TEST(LongRuns, OnlineMetricsEqualTheFullLogsAndDoNotDependOnTheLogBudget) {
  for (const char* file : {"scenarios/thesis/whole_body_push.yaml", "scenarios/safety/arm_reach_person.yaml"}) {
    SCOPED_TRACE(file);
    Scenario sc = scenarioOf(file, 0);
    sc.duration = std::min(sc.duration, 8.0);
    Simulator full(sc);
    const SimResult rf = full.run();
    const SimMetrics mf = computeMetrics(full, rf);
    const long steps = std::lround(sc.duration / sc.plant.dt);
    ASSERT_EQ(full.log().rows(), steps + 1);  // the default budget holds every step of this run
    const Batch b = batchOf(full.log(), full.model(), sc);
    EXPECT_DOUBLE_EQ(mf.max_position_error_m, b.max_e);
    EXPECT_NEAR(mf.rms_position_error_m, b.rms_e, 1e-12);
    EXPECT_DOUBLE_EQ(mf.final_position_error_m, b.final_e);
    EXPECT_DOUBLE_EQ(mf.max_orientation_error_rad, b.max_eo);
    EXPECT_DOUBLE_EQ(mf.max_abs_joint_torque_nm, b.max_tau);
    EXPECT_DOUBLE_EQ(mf.final_speed, b.final_speed);
    EXPECT_DOUBLE_EQ(mf.max_posture_deviation_rad, b.posture);
    EXPECT_DOUBLE_EQ(mf.base_travel_m, b.travel);
    if (b.deflection >= 0) {
      ASSERT_TRUE(mf.disturbance_deflection_m.has_value());
      EXPECT_NEAR(*mf.disturbance_deflection_m, b.deflection, 1e-12);
    }
    EXPECT_DOUBLE_EQ(mf.min_safety_scaling, b.min_scaling);
    EXPECT_NEAR(mf.time_within_threshold_s, b.within, 1e-9);
    if (sc.safety.enabled) EXPECT_GT(b.within, 0.0);
    if (!sc.disturbances.empty()) EXPECT_GT(b.deflection, 0.0);

    Simulator thin(sc);
    thin.setLogBudget(100 * sizeof(double) * static_cast<std::size_t>(thin.log().width));
    const SimResult rt = thin.run();
    expectSame(computeMetrics(thin, rt), mf);
    const SimLog& log = thin.log();
    EXPECT_LE(log.rows(), 102);
    EXPECT_GE(log.rows(), 50);
    EXPECT_GT(log.stride, 1);
    // Held rows: step 0, then every stride-th step, and the last step.
    EXPECT_EQ(log.at(0, log.t), 0.0);
    EXPECT_DOUBLE_EQ(log.at(log.rows() - 1, log.t), full.log().at(full.log().rows() - 1, full.log().t));
    for (int r = 1; r + 1 < log.rows(); ++r)
      EXPECT_NEAR(log.at(r, log.t) - log.at(r - 1, log.t), static_cast<double>(log.stride) * sc.plant.dt, 1e-9) << r;
    // A held row is the full log's row of that step.
    const int mid = log.rows() / 2;
    const long step = std::lround(log.at(mid, log.t) / sc.plant.dt);
    for (int c = 0; c < log.width; ++c)
      EXPECT_EQ(log.values[static_cast<std::size_t>(mid) * log.width + c],
                full.log().values[static_cast<std::size_t>(step) * log.width + c]) << log.names[c];
  }
}

// SimLog's thinning on its own: any number of rows stays within the bound, the
// held rows are the steps that are multiples of the stride (a power of two).
TEST(LongRuns, TheInMemoryLogStaysWithinItsBoundWhateverTheLength) {
  SimLog log;
  log.layout({"a", "b"}, 0);
  log.max_rows = 64;
  log.startRows(1'000'000);
  EXPECT_LE(log.values.capacity(), static_cast<std::size_t>(66 * log.width));
  std::vector<double> row(static_cast<std::size_t>(log.width), 0.0);
  int most = 0;
  for (long k = 0; k < 100'000; ++k) {
    row[0] = static_cast<double>(k);
    log.append(row.data());
    most = std::max(most, log.rows());
  }
  log.appendLast(row.data());
  EXPECT_LE(most, 65);
  EXPECT_EQ(log.stride & (log.stride - 1), 0);
  EXPECT_GE(log.stride * 64, 100'000 / 2);
  for (int r = 0; r + 1 < log.rows(); ++r) EXPECT_EQ(static_cast<long>(log.at(r, log.t)) % log.stride, 0) << r;
  EXPECT_EQ(log.at(log.rows() - 1, log.t), 99'999.0);
  EXPECT_LE(log.values.capacity(), static_cast<std::size_t>(66 * log.width));  // never reallocated past the bound
}

// The CSV written as the run goes is byte for byte the CSV of the full log at
// the same rate (the CLI and the sweep's kept logs write the first, csvText the second).
TEST(LongRuns, TheStreamedCsvIsTheFullLogsCsv) {
  Scenario sc = scenarioOf("scenarios/thesis/whole_body_push.yaml", 0);
  sc.duration = 2.0;
  const double rate = 330.0;  // not a divisor of 1 kHz: the picker rounds the period to whole steps
  Simulator sim(sc);
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "omniwbc_streamed.csv").string();
  {
    report::CsvLogStream csv(path, sim.log(), rate, sc.plant.dt);
    sim.on_record = [&csv](const double* row) { csv.add(row); };
    ASSERT_TRUE(sim.run().completed());
    csv.close();
  }
  std::ifstream in(path);
  std::stringstream streamed;
  streamed << in.rdbuf();
  const std::string text = report::csvText(sim.log(), rate, sc.plant.dt);
  EXPECT_EQ(streamed.str(), text);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 2000 / 3 + 1 + 1);  // header, t = 0, 3 ms ... 2 s, and the last row
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::remove(path.c_str());
}

// A CsvLogStream that is not closed (an exception, a failed run) leaves no file.
TEST(LongRuns, AStreamNotClosedLeavesNoFile) {
  Scenario sc = scenarioOf("scenarios/thesis/whole_body_push.yaml", 0);
  Simulator sim(sc);
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "omniwbc_unclosed.csv").string();
  {
    report::CsvLogStream csv(path, sim.log(), 100, sc.plant.dt);
    std::vector<double> row(static_cast<std::size_t>(sim.log().width), 1.0);
    csv.add(row.data());
    EXPECT_TRUE(std::filesystem::exists(path + ".tmp"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace omniwbc
