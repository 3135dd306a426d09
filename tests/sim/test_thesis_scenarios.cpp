// The thesis' experiments (scenarios/thesis/*.yaml): each figure's claim as an
// assertion on the metrics of the simulated run (docs/simulator.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/scenario_runs.hpp"

namespace omniwbc {
namespace {

using test::maxAbsError;
using test::runScenarioFile;

void expectStableAndConverged(const test::VariantRun& r, double position_tol = 1e-3, double angle_tol = 1e-3) {
  EXPECT_TRUE(r.result.completed()) << r.result.message;
  EXPECT_TRUE(r.metrics.stable);
  EXPECT_LT(r.metrics.final_position_error_m, position_tol);
  EXPECT_LT(r.metrics.final_orientation_error_rad, angle_tol);
}

TEST(ThesisScenarios, Fig5_1_BaseOnlyConvergesWithoutOvershoot) {
  const auto runs = runScenarioFile("scenarios/thesis/base_only.yaml");
  const auto& r = runs.at("base_only");
  expectStableAndConverged(r, 1e-4, 1e-4);
  // Tracking along the way while V turns pi/3: 13.3 mm before the feed-forward
  // had D's turning term (issue 15), 1.6 mm after.
  EXPECT_LT(r.metrics.max_position_error_m, 2e-3);
  EXPECT_LT(r.metrics.overshoot_ratio, 0.005);
  EXPECT_NEAR(r.metrics.base_travel_m, std::sqrt(2.0), 0.01);
}

// The feed-forward on Fig. 5.1's motion (the base turning while it travels):
// the tracking RMS at least 10x below the same run without it (measured 0.64
// mm against 9.2 mm).
TEST(ThesisScenarios, Fig5_1_FeedForwardCutsTheTrackingErrorTenfold) {
  std::vector<Scenario> with = loadScenarios(test::sourcePath("scenarios/thesis/base_only.yaml"));
  ASSERT_EQ(with.size(), 1u);
  Scenario without = with[0];
  without.controller.feed_forward = false;
  auto rms = [](const Scenario& s) {
    Simulator sim(s);
    const SimResult r = sim.run();
    return computeMetrics(sim, r).rms_position_error_m;
  };
  const double e_with = rms(with[0]), e_without = rms(without);
  std::printf("measured: Fig. 5.1 tracking RMS %.3g m with the feed-forward, %.3g m without\n", e_with, e_without);
  EXPECT_LT(e_with, 0.1 * e_without);
}

TEST(ThesisScenarios, Fig5_2_HigherStiffnessTracksTighter) {
  const auto runs = runScenarioFile("scenarios/thesis/base_stiffness_sweep.yaml");
  double previous = 1e9;
  for (const char* k : {"K=500", "K=1000", "K=5000", "K=20000"}) {
    const auto& r = runs.at(k);
    EXPECT_TRUE(r.metrics.stable) << k;
    EXPECT_LT(r.metrics.max_position_error_m, 0.7 * previous) << k;  // clearly tighter each time
    previous = r.metrics.max_position_error_m;
  }
}

TEST(ThesisScenarios, Fig5_3_DampingRatioOneDoesNotOvershootLowDampingOscillates) {
  const auto runs = runScenarioFile("scenarios/thesis/base_damping_sweep.yaml");
  const auto& critical = runs.at("xi=1");
  expectStableAndConverged(critical);
  EXPECT_LT(critical.metrics.overshoot_ratio, 0.005);
  EXPECT_EQ(critical.metrics.oscillations, 0);
  const auto& low = runs.at("xi=0.2");
  // A second-order step at xi = 0.2 overshoots by exp(-pi xi / sqrt(1 - xi^2)) = 0.527.
  EXPECT_NEAR(low.metrics.overshoot_ratio, 0.527, 0.05);
  EXPECT_GE(low.metrics.oscillations, 3);
  EXPECT_GT(runs.at("xi=0.5").metrics.overshoot_ratio, critical.metrics.overshoot_ratio);
  EXPECT_LT(runs.at("xi=0.5").metrics.overshoot_ratio, low.metrics.overshoot_ratio);
}

TEST(ThesisScenarios, Fig5_4_SoftBaseGivesWayFurtherUnderTheImpulseAndBothRecover) {
  const auto runs = runScenarioFile("scenarios/thesis/base_impulse.yaml");
  const auto& soft = runs.at("K=50");
  const auto& stiff = runs.at("K=5000");
  EXPECT_TRUE(soft.metrics.stable);
  EXPECT_TRUE(stiff.metrics.stable);
  const double soft_y = maxAbsError(soft, 1), stiff_y = maxAbsError(stiff, 1);
  EXPECT_GT(soft_y, 5.0 * stiff_y);
  EXPECT_LT(soft.metrics.final_position_error_m, 0.1 * soft_y);  // came back
  EXPECT_LT(stiff.metrics.final_position_error_m, 1e-3);
}

TEST(ThesisScenarios, Figs5_5to5_7_ErrorAxesFollowDAndCouplingsAddYaw) {
  const auto runs = runScenarioFile("scenarios/thesis/base_couplings.yaml");
  const auto& a = runs.at("phi=0, no couplings");
  const auto& b = runs.at("phi=pi/2, no couplings");
  const auto& c = runs.at("phi=pi/2, couplings");
  for (const auto* r : {&a, &b, &c}) expectStableAndConverged(*r);
  // Fig. 5.5: the motion along x of S shows on x of D.
  EXPECT_GT(maxAbsError(a, 0), 100 * maxAbsError(a, 1));
  // Fig. 5.6: from phi = pi/2 the same motion shows on y of D.
  EXPECT_GT(maxAbsError(b, 1), 100 * maxAbsError(b, 0));
  EXPECT_NEAR(maxAbsError(b, 1), maxAbsError(a, 0), 1e-3);
  // Fig. 5.7: with the couplings an acceleration along x also turns the base.
  EXPECT_GT(maxAbsError(c, 5), 5 * maxAbsError(b, 5));
}

TEST(ThesisScenarios, Figs5_8to5_9_ArmSelfMotionDriftsWithoutTheNullSpaceTaskAndSettlesWithIt) {
  const auto runs = runScenarioFile("scenarios/thesis/arm_only.yaml");
  const auto& free_arm = runs.at("no null-space task");
  const auto& held = runs.at("null-space task");
  // The tool arrives in both cases.
  EXPECT_LT(free_arm.metrics.final_position_error_m, 1e-3);
  EXPECT_LT(held.metrics.final_position_error_m, 1e-3);
  // Without the task the joints keep moving after the tool has arrived.
  EXPECT_GT(free_arm.metrics.arm_motion_after_trajectory_rad, 0.2);
  EXPECT_GT(free_arm.metrics.final_speed, 0.05);
  EXPECT_LT(held.metrics.arm_motion_after_trajectory_rad, 0.05);
  EXPECT_TRUE(held.metrics.stable);
  EXPECT_EQ(held.metrics.base_travel_m, 0.0);  // the base is locked
}

TEST(ThesisScenarios, Figs5_10to5_11_WholeBodyTheBaseMovesSoTheArmKeepsItsPosture) {
  const auto runs = runScenarioFile("scenarios/thesis/whole_body.yaml");
  const auto& r = runs.at("base follows task");
  expectStableAndConverged(r, 1e-4, 1e-4);
  EXPECT_LT(r.metrics.max_position_error_m, 0.005);
  EXPECT_GT(r.metrics.base_travel_m, 3.0);            // the tool moved sqrt(10) = 3.16 m
  EXPECT_LT(r.metrics.max_posture_deviation_rad, 0.15);
  // The thesis' secondary-task gains: the self-motion (base yaw with joints
  // 1, 3, 7) winds up until the joints hit their speed limits and the tool
  // loses its path (docs/control.md).
  const auto& thesis = runs.at("thesis gains");
  EXPECT_GT(thesis.metrics.max_posture_deviation_rad, 1.0);
  EXPECT_FALSE(thesis.metrics.stable);
  EXPECT_GT(thesis.metrics.max_position_error_m, 100 * r.metrics.max_position_error_m);
}

TEST(ThesisScenarios, Fig5_12_DeflectionUnderThePushIsFOverKAndTheRobotRecovers) {
  const auto runs = runScenarioFile("scenarios/thesis/whole_body_push.yaml");
  // K = 50: F/K = 2 m is more than the arm can give; it yields as far as its
  // torque and speed limits allow (well short of 2 m) and comes back.
  const auto& soft = runs.at("K=50");
  expectStableAndConverged(soft);
  ASSERT_TRUE(soft.metrics.disturbance_deflection_m.has_value());
  EXPECT_GT(*soft.metrics.disturbance_deflection_m, 2 * 100.0 / 500);  // far softer than K = 500
  EXPECT_LT(*soft.metrics.disturbance_deflection_m, 100.0 / 50);
  for (const auto& [label, k] : {std::pair{"K=500", 500.0}, {"K=5000", 5000.0}}) {
    const auto& r = runs.at(label);
    expectStableAndConverged(r);
    ASSERT_TRUE(r.metrics.disturbance_deflection_m.has_value());
    EXPECT_NEAR(*r.metrics.disturbance_deflection_m, 100.0 / k, 0.05 * 100.0 / k) << label;
    EXPECT_LE(r.metrics.max_abs_joint_torque_nm, 87.0);
  }
}

TEST(ThesisScenarios, Fig5_12_SoftCaseOnDrivesWithoutSpeedLimitsIsReportedAsDivergence) {
  const auto runs = runScenarioFile("scenarios/thesis/whole_body_push_k50.yaml");
  const auto& r = runs.begin()->second;
  EXPECT_EQ(r.result.end, SimResult::End::Diverged);
  EXPECT_FALSE(r.metrics.stable);
  EXPECT_NE(r.result.message.find("diverged at t = "), std::string::npos) << r.result.message;
  EXPECT_NE(r.result.message.find("qd = ["), std::string::npos);
  EXPECT_GT(r.result.end_time, 3.0);  // during the push
  EXPECT_LT(r.result.end_time, 14.0);
  // Everything recorded up to then is finite.
  for (double v : r.sim->log().values) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace omniwbc

namespace omniwbc {
namespace {

// Issue 15, item 1 in whole-body mode: with the base following the set point
// (the default posture), the null-space motion (the base spinning at 1.4
// rad/s) reaches the task through C and J-dot; the feed-forward's null-space
// coupling term (docs/control.md) keeps the tracking exact. On a path where D
// turns: RMS at least 10x below the same run without the feed-forward, on the
// velocity-controlled base and on an ideal torque-controlled one, and arm mode
// too. Measured: 0.046 / 0.042 mm against 1.87 / 1.80 mm (without the coupling
// term the feed-forward gave 1.58 / 1.49 mm).
TEST(ThesisScenarios, WholeBodyFeedForwardTracksATurningSetPointWithTheBaseFollowing) {
  const char* text = R"(
duration: 4
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  posture:
    base_follows_task: true
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40, 40]
trajectory:
  start: 0.5
  segments:
    - {offset: [0.1, 0.1, 0], rotation: {axis: [0, 0, 1], angle: pi/3}, law: quintic, duration: 1.5}
    - {offset: [-0.1, -0.1, 0], rotation: {axis: [0, 0, 1], angle: -pi/3}, law: quintic, duration: 1.5}
variants:
  - {name: velocity base, set: {}}
  - {name: torque base, set: {plant: {base_drive: torque}}}
  - {name: arm, set: {controller: {mode: arm, posture: {base_follows_task: false, kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30], kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]}}, plant: {base_drive: locked}}}
)";
  for (const Scenario& with : loadScenariosYaml(text, "turning.yaml", ".")) {
    Scenario without = with;
    without.controller.feed_forward = false;
    auto rms = [](const Scenario& s) {
      Simulator sim(s);
      const SimResult r = sim.run();
      EXPECT_TRUE(r.completed()) << r.message;
      const SimMetrics m = computeMetrics(sim, r);
      return std::pair{m.rms_position_error_m, m.max_orientation_error_rad};
    };
    const auto [e_with, o_with] = rms(with);
    const auto [e_without, o_without] = rms(without);
    std::printf("measured: turning set point [%s] RMS %.3g m with the feed-forward, %.3g m without\n",
                with.label().c_str(), e_with, e_without);
    EXPECT_LT(e_with, 0.1 * e_without) << with.label();
    EXPECT_LT(o_with, 0.1 * o_without) << with.label();
  }
}

}  // namespace
}  // namespace omniwbc
