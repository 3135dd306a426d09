// Mass and COM from wheel loads: the thesis data set, synthetic inversions in
// any tilt direction, the Monte Carlo coverage, and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

WheelLoadExperiment thesis() {
  return loadWheelLoadExperiment(test::sourcePath("examples/identification/thesis_wheel_loads.yaml"));
}

TEST(ComIdentification, ReproducesTheThesisNumbers) {
  const ComResult r = identifyCom(thesis());
  EXPECT_NEAR(r.estimate.raw_mass, 206.25, 1e-9);                  // Table 5.1
  EXPECT_NEAR(r.estimate.mass, 201.65, 1e-9);                      // eq. 5.11
  EXPECT_NEAR(std::abs(r.estimate.raw_com.x()), 0.0153758, 5e-8);  // Table 5.1 magnitudes
  EXPECT_NEAR(std::abs(r.estimate.raw_com.y()), 0.0077170, 5e-8);
  EXPECT_FALSE(r.estimate.com_corrected);  // the bars' COMs are not in the thesis
  // z by the planar moment balance about the wheels left on the ground, written
  // out independently: c_z = z_contact + (m_x' - c_x) / tan(alpha).
  const double alpha = std::asin(90.8 / 430.0);
  const double W2 = 42.15 + 67.0 + 64.5 + 29.6;
  const double mx2 = 0.215 * (-42.15 + 67.0 + 64.5 - 29.6) / W2;
  const double cz = -0.345 + (mx2 - r.estimate.raw_com.x()) / std::tan(alpha);
  EXPECT_NEAR(r.estimate.raw_com.z(), cz, 1e-9);
  EXPECT_GT(r.estimate.raw_com.z(), -0.13);  // thesis-notes: 0.12-0.13 m below the centre
  EXPECT_LT(r.estimate.raw_com.z(), -0.12);
  // Worst case of the mass: 4 x (0.45 + 0.01) + 2 x 0.01 = 1.86 kg (eq. 5.1 with 0.01 kg).
  ASSERT_EQ(r.uncertainty[0].method, "worst_case");
  EXPECT_NEAR(r.uncertainty[0].value[0], 1.86, 1e-6);
  // GUM and Monte Carlo agree on the standard deviations (a nearly linear model).
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(r.uncertainty[2].value[c], r.uncertainty[1].value[c], 0.05 * r.uncertainty[1].value[c]) << c;
}

// The default robot's base uses the identified height of the COM: the shipped
// base parameters are what the identification supports.
TEST(ComIdentification, DefaultRobotUsesTheIdentifiedComHeight) {
  const Model m = loadDefaultRobot();
  const Inertia& base = m.body_inertia[Model::kChassisBody];  // chassis + wheels, as weighed
  EXPECT_NEAR(base.mass, identifyCom(thesis()).estimate.mass, 1e-9);
  EXPECT_NEAR(base.com.z(), identifyCom(thesis()).estimate.raw_com.z(), 1e-6);
}

/// Loads of a chassis of mass W at COM c, tilted about the line of the ground
/// wheels, as the minimum-norm solution of the balance plus `twist` times its
/// self-equilibrated null-space pattern.
Eigen::VectorXd syntheticLoads(const WheelLoadExperiment& e, const WheelLoadPhase& ph, double W,
                               const Eigen::Vector3d& c, double twist) {
  // The world vertical in chassis axes, built here from scratch.
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  if (!ph.raised.empty()) {
    std::vector<Eigen::Vector3d> ground;
    for (int w = 0; w < 4; ++w)
      if (std::find(ph.raised.begin(), ph.raised.end(), w) == ph.raised.end()) ground.push_back(e.contacts[w]);
    Eigen::Vector3d axis = ground.back() - ground.front();
    axis.z() = 0;
    axis.normalize();
    if (axis.cross(e.contacts[ph.raised.front()] - ground.front()).z() < 0) axis = -axis;
    u = Eigen::AngleAxisd(ph.tilt_angle, axis).toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  }
  // Rows: sum F = W; sum F (p x u) = W (c x u) (3 rows, rank 2).
  Eigen::Matrix<double, 4, 4> A;
  Eigen::Vector4d b;
  A.row(0).setOnes();
  b[0] = W;
  for (int w = 0; w < 4; ++w) A.block<3, 1>(1, w) = e.contacts[w].cross(u);
  b.tail<3>() = W * c.cross(u);
  const Eigen::Vector4d f = A.completeOrthogonalDecomposition().solve(b);
  const Eigen::Vector4d null = A.fullPivLu().kernel().col(0);
  return f + twist * null;
}

WheelLoadExperiment syntheticExperiment() {
  WheelLoadExperiment e = thesis();
  e.subtract.clear();
  e.mc_samples = 1000;
  return e;
}

TEST(ComIdentification, InvertsSyntheticLoadsInAnyTiltDirection) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<std::vector<int>> raised_sets = {{0, 3}, {1, 2}, {0, 1}, {2, 3}};
  for (int trial = 0; trial < 40; ++trial) {
    WheelLoadExperiment e = syntheticExperiment();
    const double W = 150 + 80 * (u(rng) + 1);
    const Eigen::Vector3d c(0.05 * u(rng), 0.05 * u(rng), -0.1 + 0.1 * u(rng));
    e.phases.resize(2);
    WheelLoadPhase& tilted = e.phases[1];
    tilted.raised = raised_sets[trial % raised_sets.size()];
    tilted.span = 0.5;
    tilted.elevation = 0.05 + 0.05 * (u(rng) + 1);
    tilted.tilt_angle = std::asin(tilted.elevation / tilted.span);
    for (auto* ph : {&e.phases[0], &e.phases[1]}) {
      // Any self-equilibrated part of the (statically indeterminate) loads must not matter.
      const Eigen::VectorXd f = syntheticLoads(e, *ph, W, c, 3.0 * u(rng));
      for (int w = 0; w < 4; ++w) ph->readings[w] = {f[w]};
    }
    const ComEstimate est = estimateCom(e);
    EXPECT_NEAR(est.mass, W, 1e-9);
    EXPECT_LT((est.com - c).norm(), 1e-9) << "raised " << tilted.raised[0] << "," << tilted.raised[1];
  }
}

TEST(ComIdentification, SubtractsFixturesWithKnownCom) {
  WheelLoadExperiment e = syntheticExperiment();
  const double W = 200;
  const Eigen::Vector3d c(0.02, -0.01, -0.12), bar_com(0.3, 0.0, 0.2);
  const double bar = 5.0;
  const Eigen::Vector3d total_com = (W * c + bar * bar_com) / (W + bar);
  for (auto& ph : e.phases) {
    const Eigen::VectorXd f = syntheticLoads(e, ph, W + bar, total_com, 0.0);
    for (int w = 0; w < 4; ++w) ph.readings[w] = {f[w]};
  }
  e.subtract = {{"bar", bar, bar_com}};
  const ComEstimate est = estimateCom(e);
  EXPECT_TRUE(est.com_corrected);
  EXPECT_NEAR(est.mass, W, 1e-9);
  EXPECT_LT((est.com - c).norm(), 1e-9);
}

// With noise drawn from the documented reading model, the Monte Carlo 95 %
// interval covers the truth at about its stated rate.
TEST(ComIdentification, MonteCarloIntervalCoversTheTruthAtItsRate) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const int trials = 200;
  Eigen::Vector4i covered = Eigen::Vector4i::Zero();
  for (int t = 0; t < trials; ++t) {
    WheelLoadExperiment e = syntheticExperiment();
    e.mc_seed = 1000 + t;
    const double W = 200;
    const Eigen::Vector3d c(0.015, -0.008, -0.12);
    for (auto& ph : e.phases) {
      const Eigen::VectorXd f = syntheticLoads(e, ph, W, c, 0.0);
      for (int w = 0; w < 4; ++w) {
        ph.readings[w].clear();
        for (int r = 0; r < 2; ++r)
          ph.readings[w].push_back(f[w] + e.scale_resolution / 2 * u(rng) + e.scale_deviation * u(rng));
      }
    }
    const ComResult r = identifyCom(e);
    const auto& mc = r.uncertainty[2];
    const Eigen::Vector4d truth(W, c.x(), c.y(), c.z());
    for (int k = 0; k < 4; ++k) covered[k] += truth[k] >= mc.low[k] && truth[k] <= mc.high[k];
  }
  for (int k = 0; k < 4; ++k) {
    const double rate = static_cast<double>(covered[k]) / trials;
    EXPECT_GT(rate, 0.90) << k;  // nominal 0.95; binomial sd over 200 trials is 0.015
    EXPECT_LT(rate, 0.995) << k;
  }
}

std::string thesisText() {
  std::ifstream in(test::sourcePath("examples/identification/thesis_wheel_loads.yaml"));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void expectError(const std::string& from, const std::string& to, std::initializer_list<std::string> fragments) {
  std::string t = thesisText();
  const auto at = t.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  t.replace(at, from.size(), to);
  try {
    identifyCom(parseWheelLoadExperiment(t, "bad.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TEST(ComIdentificationErrors, MissingWheel) {
  expectError("      wheel_4: [41.7, 40.8]\n", "", {"phases[0].loads.wheel_4", "is missing"});
}
TEST(ComIdentificationErrors, NegativeLoad) {
  expectError("wheel_2: [51.4, 51.8]", "wheel_2: [51.4, -51.8]", {"phases[0].loads.wheel_2[1]", "negative load"});
}
TEST(ComIdentificationErrors, TiltedPhaseWithZeroTilt) {
  expectError("elevation: 0.0908", "elevation: 0", {"phases[1].tilt", "zero tilt"});
}
TEST(ComIdentificationErrors, FewerThanThreeWheelsWithLoad) {
  expectError("wheel_1: [54.6, 54.4]\n      wheel_2: [51.4, 51.8]", "wheel_1: [0, 0]\n      wheel_2: [0, 0]",
              {"phases[0].loads", "fewer than three wheels"});
}
TEST(ComIdentificationErrors, UnknownFixture) {
  expectError("subtract: [bar_1, bar_2]", "subtract: [bar_1, bar_3]", {"subtract[1]", "unknown fixture 'bar_3'"});
}
TEST(ComIdentificationErrors, UnknownRaisedWheel) {
  expectError("raised: [wheel_1, wheel_4]", "raised: [wheel_1, wheel_9]", {"phases[1].tilt.raised[1]", "unknown wheel"});
}

}  // namespace
}  // namespace omniwbc
