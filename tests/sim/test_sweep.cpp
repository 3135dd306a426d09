// Sweeps (docs/sweeps.md): each distribution against its analytic moments,
// the grid, reproducibility of a run from (spec, index) alone, shards, the
// sweep section's errors, and the simulated robot's error (a payload the
// controller does not know sags the tool by exactly m g / K).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "omniwbc/core/error.hpp"
#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/io/sweep_study.hpp"
#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "omniwbc/sim/sweep.hpp"
#include "omniwbc/sim/sweep_runner.hpp"

namespace omniwbc {
namespace {

SweepSpec oneParameter(SweepDistribution d, long samples) {
  SweepSpec s;
  s.samples = samples;
  s.seed = 11;
  s.parameters.push_back({{"x"}, {{"x"}}, std::move(d)});
  return s;
}

std::vector<double> draws(const SweepSpec& s, std::size_t column = 0) {
  std::vector<double> v;
  for (long i = 0; i < s.runs(); ++i) v.push_back(drawRun(s, i).values[column]);
  return v;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (const double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

constexpr long kN = 20000;

TEST(SweepDistributions, UniformFillsItsRangeEvenly) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::Uniform;
  d.low = 2;
  d.high = 5;
  std::vector<double> v = draws(oneParameter(d, kN));
  EXPECT_GE(*std::min_element(v.begin(), v.end()), 2.0);
  EXPECT_LT(*std::max_element(v.begin(), v.end()), 5.0);
  const double sd = 3 / std::sqrt(12.0);
  EXPECT_NEAR(mean(v), 3.5, 4 * sd / std::sqrt(kN));
  EXPECT_NEAR(stddev(v), sd, 0.02 * sd);
  // Kolmogorov-Smirnov against the uniform CDF (critical value at 0.1 %: 1.95 / sqrt(n)).
  std::sort(v.begin(), v.end());
  double ks = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    ks = std::max(ks, std::abs((v[i] - 2) / 3 - static_cast<double>(i + 1) / static_cast<double>(v.size())));
  EXPECT_LT(ks, 1.95 / std::sqrt(static_cast<double>(kN)));
}

TEST(SweepDistributions, NormalHasItsMeanAndDeviation) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::Normal;
  d.mean = -1;
  d.stddev = 0.25;
  const std::vector<double> v = draws(oneParameter(d, kN));
  EXPECT_NEAR(mean(v), -1, 4 * 0.25 / std::sqrt(kN));
  EXPECT_NEAR(stddev(v), 0.25, 0.025 * 0.25);
  // The fraction within one standard deviation: 68.27 %.
  const double inside = static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return std::abs(x + 1) < 0.25; }));
  EXPECT_NEAR(inside / kN, 0.6827, 0.015);
}

TEST(SweepDistributions, TruncatedNormalStaysInsideWithTheTruncatedMean) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::TruncatedNormal;
  d.mean = 0;
  d.stddev = 1;
  d.low = 0.5;
  d.high = 3;
  const std::vector<double> v = draws(oneParameter(d, kN));
  EXPECT_GE(*std::min_element(v.begin(), v.end()), 0.5);
  EXPECT_LE(*std::max_element(v.begin(), v.end()), 3.0);
  // E[x] = mu + sigma (pdf(a) - pdf(b)) / (Phi(b) - Phi(a)).
  auto pdf = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI); };
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  const double expected = (pdf(0.5) - pdf(3)) / (cdf(3) - cdf(0.5));
  EXPECT_NEAR(mean(v), expected, 0.01);
}

TEST(SweepDistributions, QuantumGivesMultiplesWithinTheRange) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::Uniform;
  d.low = 0;
  d.high = 0.005;
  d.quantum = 0.001;
  std::set<long> seen;
  for (const double x : draws(oneParameter(d, 3000))) {
    const double k = x / 0.001;
    EXPECT_NEAR(k, std::round(k), 1e-9);
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 0.005 + 1e-15);
    seen.insert(std::lround(k));
  }
  EXPECT_EQ(seen.size(), 6u);  // 0, 1, ..., 5 ms all occur
}

TEST(SweepDistributions, JointNormalReproducesTheIdentificationCovariance) {
  const ComResult res = identifyCom(loadWheelLoadExperiment(OMNIWBC_SOURCE_DIR "/examples/identification/thesis_wheel_loads.yaml"));
  const ComUncertainty& gum = res.uncertainty[1];
  ASSERT_EQ(gum.method, "gum");
  // Its diagonal is the GUM standard deviation squared, computed separately.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(std::sqrt(gum.covariance(i, i)), gum.value[i], 1e-12 * (1 + gum.value[i]));
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::JointNormal;
  d.joint_mean = Eigen::Vector4d::Zero();
  d.joint_chol = Eigen::LLT<Eigen::Matrix4d>(gum.covariance).matrixL();
  SweepSpec s = oneParameter(d, kN);
  s.parameters[0].names = {"m", "x", "y", "z"};
  s.parameters[0].paths = {{"a"}, {"b"}, {"c"}, {"d"}};
  Eigen::MatrixXd X(kN, 4);
  for (long i = 0; i < kN; ++i) X.row(i) = Eigen::Map<const Eigen::RowVector4d>(drawRun(s, i).values.data());
  const Eigen::RowVectorXd m = X.colwise().mean();
  const Eigen::MatrixXd C = (X.rowwise() - m).transpose() * (X.rowwise() - m) / (kN - 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(m[i], 0, 4 * gum.value[i] / std::sqrt(kN));
    for (int j = 0; j < 4; ++j)  // correlations too: the mass and c_z are correlated through the weighing
      EXPECT_NEAR(C(i, j) / std::sqrt(gum.covariance(i, i) * gum.covariance(j, j)),
                  gum.covariance(i, j) / std::sqrt(gum.covariance(i, i) * gum.covariance(j, j)), 0.04);
  }
}

TEST(SweepGrid, EveryCombinationAppearsSamplesTimes) {
  SweepSpec s;
  s.samples = 3;
  SweepDistribution a, b, u;
  a.kind = b.kind = SweepDistribution::Kind::Values;
  a.values = {1, 2};
  b.values = {10, 20, 30};
  u.kind = SweepDistribution::Kind::Uniform;
  u.low = 0;
  u.high = 1;
  s.parameters = {{{"a"}, {{"a"}}, a}, {{"u"}, {{"u"}}, u}, {{"b"}, {{"b"}}, b}};
  ASSERT_EQ(s.gridSize(), 6);
  ASSERT_EQ(s.runs(), 18);
  std::map<std::pair<double, double>, int> count;
  std::set<double> us;
  for (long i = 0; i < s.runs(); ++i) {
    const SweepRun r = drawRun(s, i);
    ++count[{r.values[0], r.values[2]}];
    us.insert(r.values[1]);
  }
  EXPECT_EQ(count.size(), 6u);
  for (const auto& [k, n] : count) EXPECT_EQ(n, 3) << k.first << " " << k.second;
  // Common random numbers: draw k is the same at every grid point, so grid points differ by their grid values alone.
  EXPECT_EQ(us.size(), 3u);
  for (long i = 0; i + 3 < s.runs(); ++i) EXPECT_EQ(drawRun(s, i).values[1], drawRun(s, i % 3).values[1]) << i;
  EXPECT_THROW(drawRun(s, 18), Error);
  EXPECT_THROW(drawRun(s, -1), Error);
}

TEST(SweepReproducibility, ARunDependsOnSeedAndIndexAlone) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::Normal;
  d.mean = 0;
  d.stddev = 1;
  const SweepSpec s = oneParameter(d, 100);
  // Drawn in any order (as threads and shards do), run 37 is the same.
  const SweepRun a = drawRun(s, 37);
  for (long i = 99; i >= 0; --i) drawRun(s, i);
  const SweepRun b = drawRun(s, 37);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.values, b.values);
  // Another seed gives other runs; neighbouring indices are not correlated.
  SweepSpec t = s;
  t.seed = 12;
  EXPECT_NE(drawRun(t, 37).values, a.values);
  std::vector<double> x, y;
  for (long i = 0; i + 1 < 100; ++i) {
    x.push_back(drawRun(s, i).values[0]);
    y.push_back(drawRun(s, i + 1).values[0]);
  }
  EXPECT_LT(std::abs(rankCorrelation(x, y)), 0.35);
}

TEST(SweepShards, ShardsPartitionTheRuns) {
  std::vector<int> hits(103, 0);
  for (long k = 0; k < 4; ++k)
    for (const long i : shardIndices(103, k, 4)) ++hits[static_cast<std::size_t>(i)];
  for (const int h : hits) EXPECT_EQ(h, 1);
  EXPECT_THROW(shardIndices(10, 4, 4), Error);
  EXPECT_THROW(shardIndices(10, 0, 0), Error);
}

TEST(SweepRankCorrelation, MonotoneIsOneReversedIsMinusOne) {
  std::vector<double> x, y, z;
  for (int i = 0; i < 50; ++i) {
    x.push_back(i);
    y.push_back(std::exp(0.1 * i));  // nonlinear but monotone
    z.push_back(-i * i);
  }
  EXPECT_NEAR(rankCorrelation(x, y), 1.0, 1e-12);
  EXPECT_NEAR(rankCorrelation(x, z), -1.0, 1e-12);
  EXPECT_EQ(rankCorrelation(x, std::vector<double>(50, 3.0)), 0.0);
  // With ties: x = 1 2 2 3, y = 1 2 3 4 -> ranks 0 1.5 1.5 3 vs 0 1 2 3: rho = 0.9487.
  EXPECT_NEAR(rankCorrelation({1, 2, 2, 3}, {1, 2, 3, 4}), 0.948683, 1e-6);
}

// ---- The sweep section of a scenario file ----

const char* kStudy = R"(
duration: 1
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1000, 1000, 1000, 100, 100, 100]
  posture:
    kp: [0, 0, 0,  50, 50, 50, 50, 10, 10, 10]
    kd: [10, 10, 10,  10, 10, 10, 10, 10, 10, 10]
plant:
  base_drive: locked
sweep:
  samples: 4
  seed: 3
  parameters:
    K: {path: ["controller.stiffness[2]", "controller.stiffness[1]"], values: [500, 2000]}
    payload: {path: plant.payload.mass, uniform: [0, 2]}
    delay: {path: sensors.delay, uniform: [0, 0.003], quantum: 0.001}
)";

std::string studyError(const std::string& text) {
  try {
    SweepStudy::fromYaml(text, "study.yaml", ".");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(SweepStudyFile, EachRunGetsItsValuesAtTheirPaths) {
  const SweepStudy study = SweepStudy::fromYaml(kStudy, "study.yaml", ".");
  ASSERT_EQ(study.spec().runs(), 8);
  EXPECT_EQ(study.spec().columns(), (std::vector<std::string>{"K", "payload", "delay"}));
  for (long i = 0; i < 8; ++i) {
    const SweepRun run = drawRun(study.spec(), i);
    const Scenario s = study.scenarioFor(run);
    EXPECT_EQ(s.variant, "run " + std::to_string(i));
    EXPECT_DOUBLE_EQ(s.controller.impedance.K(2, 2), run.values[0]);
    EXPECT_DOUBLE_EQ(s.controller.impedance.K(1, 1), run.values[0]);  // a column may set several fields
    EXPECT_DOUBLE_EQ(s.controller.impedance.K(0, 0), 1000);  // untouched
    EXPECT_DOUBLE_EQ(s.model_error.payload_mass, run.values[1]);
    EXPECT_EQ(s.model_error.payload_frame, s.model->tool_frame);
    EXPECT_NEAR(s.sensors.delay, run.values[2], 1e-15);
    EXPECT_EQ(s.sensors.seed, static_cast<unsigned>((run.seed >> 32) ^ (run.seed & 0xffffffffULL)));
  }
  // The nominal scenario is the file without its sweep.
  EXPECT_EQ(study.nominal().model_error.payload_mass, 0.0);
  EXPECT_EQ(study.nominal().variant, "");
}

TEST(SweepStudyFile, RangesTheReaderRefusesFailAtLoadNamingTheValue) {
  // A stiffness range reaching below zero: refused when the study is read, not in run 517.
  const std::string e = studyError(replaced(kStudy, "values: [500, 2000]", "uniform: [-100, 2000]"));
  EXPECT_NE(e.find("sweep.parameters.K = -100"), std::string::npos) << e;
  EXPECT_NE(e.find("positive definite"), std::string::npos) << e;
  // A delay that is not a whole number of steps, without the quantum.
  const std::string d = studyError(replaced(kStudy, ", quantum: 0.001", ""));
  EXPECT_NE(d.find("sensors.delay"), std::string::npos) << d;
}

TEST(SweepStudyFile, BadSectionsAreRefusedWithTheField) {
  struct Case {
    std::string from, to, expect;
  } cases[] = {
      {"controller.stiffness[2]", "controller.stifness[2]", "stifness"},  // the reader's unknown key
      {"controller.stiffness[2]", "controller.stiffness[9]", "past the end"},
      {"\"controller.stiffness[2]\"", "controller", "not a number"},
      {"controller.stiffness[2]", "controller..x", "not a path"},
      {"[\"controller.stiffness[2]\", \"controller.stiffness[1]\"]", "[]", "at least one field"},
      {"\"controller.stiffness[1]\"]", "\"controller.stiffness[2]\"]", "set twice"},
      {"values: [500, 2000]", "values: []", "at least one value"},
      {"uniform: [0, 2]", "uniform: [2, 0]", "low < high"},
      {"uniform: [0, 2]", "uniform: [0, 2], normal: {mean: 0, std: 1}", "exactly one of"},
      {"samples: 4", "samples: 0", "sweep.samples"},
      {"samples: 4", "samples: 4\n  color: red", "color"},
      {"payload: {path: plant.payload.mass, uniform: [0, 2]}", "payload: {uniform: [0, 2]}", "needs a path"},
      {"delay: {path: sensors.delay", "delay: {path: plant.payload.mass", "set twice"},
  };
  for (const Case& c : cases) {
    const std::string e = studyError(replaced(kStudy, c.from, c.to));
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.to << " -> " << e;
  }
  EXPECT_NE(studyError(std::string(kStudy) + "variants:\n  - {name: a, set: {}}\n").find("cannot list variants"),
            std::string::npos);
  // A file without a sweep is not a study.
  EXPECT_NE(studyError("duration: 1\n").find("no sweep section"), std::string::npos);
}

TEST(SweepStudyFile, ErrorsKeepTheirLineAndColumn) {
  // Each run's tree is parsed from the text (a clone loses the marks): the error names line 6.
  const std::string e = studyError(replaced(kStudy, "mode: arm", "mode: armm"));
  EXPECT_NE(e.find("study.yaml:6:"), std::string::npos) << e;
}

TEST(SweepStudyFile, PathsAreCheckedAndComparedAsFields) {
  const std::string dup = studyError(replaced(kStudy, "\"controller.stiffness[1]\"]", "\"controller.stiffness[02]\"]"));
  EXPECT_NE(dup.find("set twice"), std::string::npos) << dup;  // [02] is [2]
  for (const char* bad : {"sweep.samples", "variants[0]", "a[0]b", "a]", "a.[0]"}) {
    const std::string e = studyError(replaced(kStudy, "path: plant.payload.mass", std::string("path: \"") + bad + "\""));
    EXPECT_FALSE(e.empty()) << bad;
  }
}

TEST(SweepDistributions, QuantumMultiplesAreEquallyLikelyAndExact) {
  SweepDistribution d;
  d.kind = SweepDistribution::Kind::Uniform;
  d.low = 1000;
  d.high = 1005;
  d.quantum = 1;
  std::map<double, int> n;
  for (const double x : draws(oneParameter(d, 6000))) ++n[x];
  ASSERT_EQ(n.size(), 6u);
  for (const auto& [x, c] : n) EXPECT_NEAR(c, 1000, 4 * std::sqrt(1000.0 * 5 / 6)) << x;  // the ends too
  d.low = 0;
  d.high = 0.3;
  d.quantum = 0.1;
  std::set<double> v;
  for (const double x : draws(oneParameter(d, 400))) v.insert(x);
  EXPECT_EQ(v, (std::set<double>{0.0, 0.1, 0.2, 0.3}));  // 0.3, not 0.30000000000000004
  // A truncated normal's draws stay multiples within [min, max].
  SweepDistribution t;
  t.kind = SweepDistribution::Kind::TruncatedNormal;
  t.mean = 450;
  t.stddev = 100;
  t.low = 405;
  t.high = 495;
  t.quantum = 10;
  for (const double x : draws(oneParameter(t, 500))) {
    EXPECT_GE(x, 410);
    EXPECT_LE(x, 490);
  }
  EXPECT_NE(studyError(replaced(kStudy, "uniform: [0, 2]}", "truncated_normal: {mean: 450, std: 100, min: 410, max: 490}, quantum: 100}"))
                .find("no multiple"),
            std::string::npos);
  EXPECT_NE(studyError(replaced(kStudy, "values: [500, 2000]", "values: [500, 2000], quantum: 10")).find("goes with"),
            std::string::npos);
}

TEST(SweepGrid, AGridTooLargeToCountIsRefused) {
  // 2^64 + 418 grid points once wrapped to 418 runs.
  std::string big = kStudy;
  std::string params;
  for (const int n : {31, 673, 853, 5821, 11683, 15242}) {
    params += "    g" + std::to_string(n) + ": {path: z.g" + std::to_string(n) + ", values: [";
    for (int i = 0; i < n; ++i) params += (i ? ", " : "") + std::string("0.001");
    params += "]}\n";
  }
  big = replaced(big, "    K: {", params + "    K: {");
  const std::string e = studyError(big);
  EXPECT_NE(e.find("more than the limit"), std::string::npos) << e.substr(0, 300);
}

TEST(SweepStudyFile, ASweepFileStillRunsAsItsNominalScenario) {
  // omniwbc sim on a study file runs the file as written (the sweep validated, not applied).
  const std::vector<Scenario> s = loadScenariosYaml(kStudy, "study.yaml", ".");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].model_error.payload_mass, 0.0);
  EXPECT_THROW(loadScenariosYaml(replaced(kStudy, "values: [500, 2000]", "values: []"), "study.yaml", "."), Error);
}

// ---- The simulated robot's error ----

TEST(ModelError, TrueModelAddsThePayloadAndTheChassisError) {
  const Model nominal = loadDefaultRobot();
  ModelError e;
  e.chassis_mass = 4;
  e.chassis_com = Vec3(0.01, -0.02, 0.03);
  e.payload_mass = 2;
  e.payload_point = Vec3(0, 0, 0.05);
  const Model m = trueModel(nominal, e);
  const Inertia& c0 = nominal.body_inertia[Model::kChassisBody];
  const Inertia& c1 = m.body_inertia[Model::kChassisBody];
  EXPECT_DOUBLE_EQ(c1.mass, c0.mass + 4);
  EXPECT_TRUE(c1.com.isApprox(c0.com + e.chassis_com));
  // The payload's body: mass + 2 and the COM moved towards the payload point (in the body frame).
  const Frame& tool = nominal.frames[static_cast<std::size_t>(nominal.tool_frame)];
  const Inertia& b0 = nominal.body_inertia[static_cast<std::size_t>(tool.body)];
  const Inertia& b1 = m.body_inertia[static_cast<std::size_t>(tool.body)];
  EXPECT_DOUBLE_EQ(b1.mass, b0.mass + 2);
  EXPECT_TRUE(b1.com.isApprox((b0.mass * b0.com + 2 * tool.placement.act(e.payload_point)) / (b0.mass + 2), 1e-12));
  e.chassis_mass = -1e4;
  EXPECT_THROW(trueModel(nominal, e), Error);
}

TEST(ModelError, TheBaseLoopIsTunedForTheNominalRobot) {
  // A heavier chassis than the controller's model: the base's velocity loop,
  // tuned on the model (gain M_nominal / T_b), gives the true robot a slower
  // base (time constant T_b M_true / M_nominal), so the base tracks its command worse.
  // The base alone moves 1 m along x in 2 s; its low-level loop follows the admittance's command.
  std::string text = replaced(replaced(kStudy, "  mode: arm", "  mode: base"), "plant:\n  base_drive: locked\n",
                              "trajectory:\n  segments:\n    - {offset: [1, 0, 0], law: quintic, duration: 2}\n");
  std::vector<Scenario> s = loadScenariosYaml(text, "study.yaml", ".");
  Scenario nominal = s[0];
  nominal.duration = 3;
  Scenario heavy = nominal;
  heavy.model_error.chassis_mass = 2 * nominal.model->body_inertia[Model::kChassisBody].mass;
  auto tracking = [](const Scenario& sc) {
    Simulator sim(sc);
    const SimResult r = sim.run();
    EXPECT_TRUE(r.completed()) << r.message;
    return computeMetrics(sim, r).base_velocity_tracking_rms;
  };
  const double a = tracking(nominal), b = tracking(heavy);
  EXPECT_GT(a, 0.0);
  EXPECT_GT(b, 1.3 * a) << "nominal " << a << ", heavy " << b;
}

TEST(ModelError, AnUnknownPayloadSagsTheToolByMgOverK) {
  // The controller compensates the gravity of the file's robot only: at rest,
  // the task's spring carries the payload's weight, so the tool sits m g / K
  // below its set point (eq. 3.6's static equilibrium, J-bar^T removing the posture torque).
  const SweepStudy study = SweepStudy::fromYaml(kStudy, "study.yaml", ".");
  for (const double K : {500.0, 2000.0})
    for (const double mass : {0.5, 2.0}) {
      SweepRun run = drawRun(study.spec(), 0);
      run.values = {K, mass, 0.0};
      Scenario s = study.scenarioFor(run);
      s.duration = 3;
      Simulator sim(s);
      const SimResult r = sim.run();
      ASSERT_TRUE(r.completed()) << r.message;
      const SimLog& log = sim.log();
      const int last = log.rows() - 1;
      const double ez = log.vec<3>(last, log.error).z();  // in D (= S axes here, no rotation)
      const double sag = mass * 9.81 / K;
      EXPECT_NEAR(std::abs(ez), sag, 0.01 * sag) << "K " << K << " m " << mass;
    }
}

}  // namespace
}  // namespace omniwbc
