// Faults in the loop on the built-in engine (docs/reliability.md, "Faults in
// the loop"): each fault's documented reaction, measured on the true state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omniwbc/core/error.hpp"
#include "omniwbc/sim/sensor.hpp"
#include "sim/fault_runs.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

using test::FaultRun;
using test::faultScenario;
using test::faultScenarioLoaded;
using test::runFaults;

std::string loadError(const std::string& faults, const std::string& extra = "") {
  try {
    faultScenarioLoaded(faultScenario(faults, 3.0, extra));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(sim_FaultsFile, ReadsEveryKindAndRefusesBadFields) {
  const Scenario s = faultScenarioLoaded(faultScenario(R"(
  - {kind: dropout, start: 0.5, duration: 0.05, signals: [qd]}
  - {kind: frozen_odometry, start: 1, duration: 0.5}
  - {kind: spike, start: 0.3, joint: panda_joint2, q: 0.2}
  - {kind: spike, start: 0.3, joint: 4, qd: 2, period: 0.05, duration: 0.5}
  - {kind: base_command_loss, start: 1, duration: 1.5}
  - {kind: torque_bias, start: 0.5, duration: 1, joint: panda_joint4, value: 5}
  - {kind: torque_bias, start: 0.5, duration: 1, bias: [1, 2, 3, 4, 5, 6, 7]}
)", 3.0, "plant: {base_command_timeout: 0.05, base_stop_deceleration: [2, 2, 3]}\nsensors: {stale_timeout: 0.03}\n"));
  ASSERT_EQ(s.faults.size(), 7u);
  EXPECT_EQ(s.faults[0].kind, FaultEvent::Kind::Dropout);
  EXPECT_FALSE(s.faults[0].q);
  EXPECT_TRUE(s.faults[0].qd);
  EXPECT_EQ(s.faults[2].joint, 4);  // panda_joint2 is coordinate 4 (after the 3 base coordinates)
  EXPECT_EQ(s.faults[2].duration, 0.0);
  EXPECT_DOUBLE_EQ(s.faults[3].period, 0.05);
  EXPECT_DOUBLE_EQ(s.faults[5].bias[6], 5.0);
  EXPECT_DOUBLE_EQ(s.faults[6].bias[3], 1.0);
  EXPECT_DOUBLE_EQ(s.plant.base_command_timeout, 0.05);
  EXPECT_DOUBLE_EQ(s.plant.base_stop_deceleration[2], 3.0);
  EXPECT_DOUBLE_EQ(s.sensors.stale_timeout, 0.03);

  EXPECT_NE(loadError("  - {kind: glitch, start: 0, duration: 1}\n").find("'glitch' is not one of"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: dropout, start: 0, duration: 1, joint: 3}\n").find("joint"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: dropout, start: 0}\n").find("duration"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: dropout, start: -1, duration: 1}\n").find("start"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: dropout, start: 0, duration: 1, signals: [q, q]}\n").find("twice"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: spike, start: 0, joint: elbow, q: 1}\n").find("unknown joint 'elbow'"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: spike, start: 0, joint: 10, q: 1}\n").find("joint"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: spike, start: 0, joint: 4}\n").find("needs q, qd"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: torque_bias, start: 0, duration: 1, joint: base_x, value: 1}\n").find("arm joint"),
            std::string::npos);
  EXPECT_NE(loadError("  - {kind: torque_bias, start: 0, duration: 1, bias: [1, 2]}\n").find("7 numbers"), std::string::npos);
  EXPECT_NE(loadError("  - {kind: torque_bias, start: 0, duration: 1, joint: 4, value: 1e5}\n").find("N m"),
            std::string::npos);
  EXPECT_NE(loadError("", "plant: {base_command_timeout: 0.0005}\n").find("controller period"), std::string::npos);
  EXPECT_NE(loadError("", "plant: {base_stop_deceleration: [1, 0, 1]}\n").find("base_stop_deceleration[1]"),
            std::string::npos);
  // The errors name the file, the line and the field.
  EXPECT_NE(loadError("  - {kind: dropout, start: 0, duration: 0}\n").find("faults.yaml:"), std::string::npos);
}

TEST(sim_FaultsSensor, DropoutHoldsSpikeAddsOneStepAndTheAgeCounts) {
  const double dt = 1e-3;
  FaultEvent drop;
  drop.start = 0.0105;  // active at the steps 11..15
  drop.duration = 0.005;
  FaultEvent spike;
  spike.kind = FaultEvent::Kind::Spike;
  spike.start = 0.0195;  // fires at step 20
  spike.joint = 4;
  spike.spike_q = 0.5;
  Sensor sensor(SensorModel{}, 10, dt, 3, {drop, spike});
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10), qd = Eigen::VectorXd::Zero(10);
  sensor.reset(q, qd);
  for (int k = 0; k <= 30; ++k) {
    const double t = k * dt;
    q.setConstant(t);
    sensor.measure(q, qd, t);
    if (k >= 11 && k <= 15) {
      EXPECT_DOUBLE_EQ(sensor.q()[7], 10 * dt) << k;  // held at the last fresh value
      EXPECT_NEAR(sensor.age(), (k - 10) * dt, 1e-12) << k;
    } else {
      EXPECT_EQ(sensor.age(), 0.0) << k;
      EXPECT_DOUBLE_EQ(sensor.q()[4], t + (k == 20 ? 0.5 : 0.0)) << k;
    }
  }
}

// Base command loss: the engine's watchdog brings the base to rest at its
// deceleration after the timeout; the bound is computed from the scenario.
TEST(sim_FaultsBuiltin, LostBaseCommandStreamStopsTheBaseByTheWatchdog) {
  const double t0 = 1.0, lost = 1.5;
  auto run = [&](double timeout) {
    return runFaults(faultScenarioLoaded(faultScenario(
        "  - {kind: base_command_loss, start: 1.0, duration: 1.5}\n", 3.0,
        "plant: {base_command_timeout: " + std::to_string(timeout) + "}\n")));
  };
  const Scenario s = faultScenarioLoaded(faultScenario(""));
  const FaultRun r = run(s.plant.base_command_timeout);
  ASSERT_TRUE(r.allFinite());
  const double v0 = r.baseSpeed(r.row(t0));
  ASSERT_GT(v0, 0.2) << "the base must be moving when the stream is lost";
  // Stopping time: the timeout, the ramp v0 / a (the slowest axis: x and y share
  // a here), then the velocity loop's lag: below 1 % of v0 five time constants later.
  const PlantConfig& p = s.plant;
  const double a = std::min(p.base_stop_deceleration[0], p.base_stop_deceleration[1]);
  const double t_stop = t0 + p.base_command_timeout + 1.1 * v0 / a + 5 * p.base_time_constant + 0.01;
  ASSERT_LT(t_stop, t0 + lost);
  double worst = 0;
  for (int k = r.row(t_stop); k < r.row(t0 + lost); ++k) worst = std::max(worst, r.baseSpeed(k));
  EXPECT_LT(worst, 0.01) << "base speed after the watchdog's stopping time, v0 = " << v0;
  double t_rest = -1;  // measured: the first time the base is below 0.01 m/s for good (within the loss)
  for (int k = r.row(t0 + lost) - 1; k > r.row(t0) && r.baseSpeed(k) < 0.01; --k) t_rest = k * r.dt;
  std::printf("base_command_loss (builtin): v0 %.3f m/s, bound %.3f s after the loss, at rest after %.3f s, worst %.4f m/s\n",
              v0, t_stop - t0, t_rest - t0, worst);
  // Before the timeout the base still follows its last command (the watchdog waits).
  EXPECT_GT(r.baseSpeed(r.row(t0 + 0.5 * p.base_command_timeout)), 0.5 * v0);
  // Without the watchdog (a timeout longer than the loss) the base keeps going: the test discriminates.
  const FaultRun off = run(100.0);
  EXPECT_GT(off.baseSpeed(off.row(t_stop)), 0.5 * v0);
}

// A dropout shorter than sensors.stale_timeout: the controller runs on the held
// values (a delay of at most the timeout) and stays stable: the true task error
// departs from the fault-free run's by less than the motion during the hold.
TEST(sim_FaultsBuiltin, ShortDropoutIsRiddenThroughWithABoundedError) {
  const FaultRun ref = runFaults(faultScenarioLoaded(faultScenario("")));
  const Scenario s = faultScenarioLoaded(faultScenario("  - {kind: dropout, start: 1.0, duration: 0.015}\n"));
  const FaultRun r = runFaults(s);
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  ASSERT_TRUE(r.allFinite());
  EXPECT_EQ(r.result.stale_sensor_cycles, 0);
  ASSERT_LT(0.015, s.sensors.stale_timeout);
  // The measurement lags the truth by at most v T_d (v: the fastest true speed of the task frame).
  double v = 0, dev = 0;
  for (int k = 1; k < r.log.rows(); ++k) {
    const double dx = r.log.at(k, r.log.pose_p, 0) - r.log.at(k - 1, r.log.pose_p, 0);
    v = std::max(v, std::abs(dx) / r.dt);
    dev = std::max(dev, std::abs(r.positionError(k) - ref.positionError(k)));
  }
  EXPECT_LT(dev, v * 0.015) << "v = " << v;
  std::printf("short dropout (builtin): error deviation %.5f m, bound v T_d = %.5f m\n", dev, v * 0.015);
  EXPECT_GT(dev, 0.0);  // the fault did act
}

// A dropout longer than sensors.stale_timeout: the safe output from the timeout
// to the end of the dropout (counted), base command 0, then the law again.
TEST(sim_FaultsBuiltin, LongDropoutGivesTheSafeOutputUntilFreshData) {
  const double t0 = 1.0, d = 0.1;
  const Scenario s = faultScenarioLoaded(faultScenario("  - {kind: dropout, start: 1.0, duration: 0.1}\n"));
  const FaultRun r = runFaults(s);
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  const double timeout = s.sensors.stale_timeout;
  const long expected = std::lround((d - timeout) / s.plant.dt);
  EXPECT_NEAR(static_cast<double>(r.result.stale_sensor_cycles), static_cast<double>(expected), 1.0);
  for (int k = r.row(t0 + timeout + 2e-3); k < r.row(t0 + d - 1e-3); ++k) {
    EXPECT_EQ(r.log.at(k, r.log.safe), 1.0) << k;
    EXPECT_EQ(r.log.at(k, r.log.base_cmd, 0), 0.0) << k;
  }
  for (int k = r.row(t0 + d + 2e-3); k < r.log.rows(); ++k) ASSERT_EQ(r.log.at(k, r.log.safe), 0.0) << k;
  // The base slows in the hold: at most its speed at the timeout times exp(-hold / T_b) (+ 1 cm/s for the arm's push).
  const double v_hold = r.baseSpeed(r.row(t0 + timeout));
  const double hold = d - timeout - 2e-3;
  EXPECT_LT(r.baseSpeed(r.row(t0 + d - 1e-3)), v_hold * std::exp(-hold / s.plant.base_time_constant) + 0.01);
  // When the data returns the law restarts from the hold's torque (Controller::resume): no arm
  // torque steps by more than the torque-rate limit taud_max per controller period (before:
  // reset() dropped the limit for the first command, a jump bounded by tau_max only).
  const Model& m = *s.model;
  const double period = 1.0 / s.controller_rate_hz;
  double worst = 0;
  for (int k = std::max(1, r.row(t0 + d - 2e-3)); k < r.row(t0 + d + 0.3); ++k)
    for (int j = m.n_base; j < m.nv; ++j) {
      const double step = std::abs(r.log.at(k, r.log.tau, j) - r.log.at(k - 1, r.log.tau, j));
      worst = std::max(worst, step / (m.limits[j].taud_max * period));
    }
  EXPECT_LE(worst, 1.0 + 1e-9);
  double e_max = 0;
  for (int k = r.row(t0); k < r.log.rows(); ++k) e_max = std::max(e_max, r.positionError(k));
  std::printf("long dropout (builtin): torque steps after the hold at most %.3f of the rate limit\n", worst);
  std::printf("long dropout (builtin): %ld stale cycles, base %.3f -> %.4f m/s in the hold, largest error after %.4f m\n",
              r.result.stale_sensor_cycles, v_hold, r.baseSpeed(r.row(t0 + d - 1e-3)), e_max);
}

// A frozen odometry: the base's pose and rates hold; after the stale timeout
// the controller's safe output with a fresh arm (base command 0, the arm damped):
// the base travels at most v0 (timeout + T_b) past the freeze and comes to rest.
TEST(sim_FaultsBuiltin, FrozenOdometryStopsTheBaseWithinABoundedDistance) {
  const double t0 = 1.0, d = 0.5;
  auto run = [&](const std::string& extra) {
    return runFaults(faultScenarioLoaded(faultScenario("  - {kind: frozen_odometry, start: 1.0, duration: 0.5}\n", 3.0, extra)));
  };
  const Scenario s = faultScenarioLoaded(faultScenario(""));
  const FaultRun r = run("");
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  const double v0 = r.baseSpeed(r.row(t0));
  ASSERT_GT(v0, 0.2);
  EXPECT_NEAR(static_cast<double>(r.result.stale_sensor_cycles), (d - s.sensors.stale_timeout) / s.plant.dt, 1.0);
  auto travel = [&](const FaultRun& f, double t1) {
    return std::hypot(f.log.at(f.row(t1), f.log.q, 0) - f.log.at(f.row(t0), f.log.q, 0),
                      f.log.at(f.row(t1), f.log.q, 1) - f.log.at(f.row(t0), f.log.q, 1));
  };
  const double bound = v0 * (s.sensors.stale_timeout + s.plant.dt + s.plant.base_time_constant) * 1.1 + 0.005;
  EXPECT_LT(travel(r, t0 + d), bound);
  EXPECT_LT(r.baseSpeed(r.row(t0 + d) - 1), 0.01);
  // Without the staleness check the controller drives on: the base goes further.
  const FaultRun off = run("sensors: {stale_timeout: 100}\n");
  EXPECT_GT(travel(off, t0 + d), 2 * bound);
  std::printf("frozen odometry (builtin): v0 %.3f m/s, travel %.4f m (bound %.4f), without the check %.4f m\n", v0,
              travel(r, t0 + d), bound, travel(off, t0 + d));
}

// Spikes: a plausible spike passes the input check and the torque-rate limit
// bounds what it does to the arm; an absurd one (beyond Controller::kMaxInput*)
// gives the safe output for that cycle only, counted.
TEST(sim_FaultsBuiltin, SpikesAreBoundedByTheTorqueRateLimitOrRefused) {
  const FaultRun ref = runFaults(faultScenarioLoaded(faultScenario("")));
  const Scenario s = faultScenarioLoaded(faultScenario(
      "  - {kind: spike, start: 0.5, joint: panda_joint2, q: 0.2, qd: 2, period: 0.05, duration: 1.0}\n"));
  const FaultRun r = runFaults(s);
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  // Each arm torque moves by at most taud_max dt per cycle (controller.limits.torque_rate).
  const Model& m = *s.model;
  double worst_rate = 0;
  for (int k = 1; k < r.log.rows(); ++k)
    for (int j = m.n_base; j < m.nv; ++j)
      worst_rate = std::max(worst_rate, std::abs(r.log.at(k, r.log.tau, j) - r.log.at(k - 1, r.log.tau, j)) /
                                            (m.limits[j].taud_max * s.controller.dt));
  EXPECT_LE(worst_rate, 1.0 + 1e-9);
  double dev = 0;
  for (int k = 0; k < r.log.rows(); ++k) dev = std::max(dev, std::abs(r.positionError(k) - ref.positionError(k)));
  // 1 mm: what the spikes do through torques held to the rate limit (and more than they do without it, below).
  constexpr double kSpikeBound = 0.001;
  EXPECT_LT(dev, kSpikeBound) << "20 spikes of 0.2 rad and 2 rad/s on joint 2";
  // Without the torque-rate limit the same spikes reach the arm as torque steps (to tau_max): a larger deviation.
  const std::string spikes = "  - {kind: spike, start: 0.5, joint: panda_joint2, q: 0.2, qd: 2, period: 0.05, duration: 1.0}\n";
  std::string unlimited = faultScenario(spikes);
  unlimited.replace(unlimited.find("trajectory:"), 0, "  limits: {torque_rate: false}\n");
  const FaultRun ref_off = runFaults(faultScenarioLoaded(faultScenario("").replace(
      faultScenario("").find("trajectory:"), 0, "  limits: {torque_rate: false}\n")));
  const FaultRun off = runFaults(faultScenarioLoaded(unlimited));
  double dev_off = 0, tau_step_off = 0;
  for (int k = 0; k < off.log.rows(); ++k) dev_off = std::max(dev_off, std::abs(off.positionError(k) - ref_off.positionError(k)));
  for (int k = 1; k < off.log.rows(); ++k)
    tau_step_off = std::max(tau_step_off, std::abs(off.log.at(k, off.log.tau, 4) - off.log.at(k - 1, off.log.tau, 4)));
  EXPECT_GT(tau_step_off, 2 * m.limits[4].taud_max * s.controller.dt);
  EXPECT_GT(dev_off, kSpikeBound);  // the bound holds because of the limit
  std::printf("spikes (builtin): error deviation %.5f m, largest torque step / (taud_max dt) %.3f; without the rate limit "
              "%.5f m, torque steps up to %.1f N m\n", dev, worst_rate, dev_off, tau_step_off);

  const FaultRun absurd = runFaults(faultScenarioLoaded(faultScenario(
      "  - {kind: spike, start: 0.5, joint: panda_joint2, q: 1e7, period: 0.1, duration: 0.5}\n")));
  ASSERT_TRUE(absurd.allFinite());
  EXPECT_EQ(absurd.result.safe_output_cycles, 5);  // at 0.5, 0.6, ..., 0.9 s
  EXPECT_EQ(absurd.result.end, SimResult::End::ControllerFault);
  EXPECT_EQ(absurd.result.end_time, ref.result.end_time);  // the run goes on to its end
}

// A torque-sensor bias: the momentum observer's residual settles at the bias
// (r -> tau_bias at the gain K_O), so a bias above the detection threshold is a
// (false) collision on that joint, detected within ln(b / (b - th)) / K_O, and
// one below it is not (the residual ratio b / th).
TEST(sim_FaultsBuiltin, TorqueBiasShowsInTheObserverResidualAndAboveTheThresholdIsDetected) {
  const std::string observer = R"(
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  observer: {gain: 50, detection: {threshold: 8}}
)";
  auto scenario = [&](double bias) {
    std::string text = "duration: 2\nstart:\n  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]\n" + observer;
    if (bias != 0)
      text += "faults:\n  - {kind: torque_bias, start: 0.5, duration: 1.5, joint: panda_joint4, value: " +
              std::to_string(bias) + "}\n";
    return faultScenarioLoaded(text);
  };
  const FaultRun ref = runFaults(scenario(0));
  ASSERT_LT(ref.result.max_residual_ratio, 0.2);
  const double th = 8, gain = 50;
  const FaultRun low = runFaults(scenario(4));
  ASSERT_TRUE(low.allFinite());
  EXPECT_LT(low.result.collision_time, 0);
  EXPECT_NEAR(low.result.max_residual_ratio, 4 / th, 0.2 * 4 / th);
  const FaultRun high = runFaults(scenario(16));
  ASSERT_TRUE(high.allFinite());
  ASSERT_GE(high.result.collision_time, 0.5);
  EXPECT_EQ(high.result.collision_joint, 6);  // panda_joint4
  EXPECT_LT(high.result.collision_time, 0.5 + std::log(16 / (16 - th)) / gain + 0.02);
  std::printf("torque bias (builtin): ratio %.3f at 4 N m (expected %.3f), detected %.4f s after the start (model %.4f s)\n",
              low.result.max_residual_ratio, 4 / th, high.result.collision_time - 0.5, std::log(16 / (16 - th)) / gain);
}

// Faults the engine cannot carry are refused when the simulator is made, not
// ignored (review: base_command_loss did nothing on a torque-driven base).
TEST(sim_FaultsBuiltin, ABaseCommandLossOnABaseWithoutAVelocityLoopIsRefused) {
  const Scenario s = faultScenarioLoaded(
      faultScenario("  - {kind: base_command_loss, start: 1.0, duration: 0.5}\n", 3.0, "plant: {base_drive: torque}\n"));
  try {
    Simulator sim(s);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("velocity-driven base"), std::string::npos) << e.what();
  }
  // The same fault on the velocity-driven default base is accepted.
  EXPECT_NO_THROW(Simulator(faultScenarioLoaded(faultScenario("  - {kind: base_command_loss, start: 1.0, duration: 0.5}\n"))));
}


// After a lost base command stream the base takes the commands again: it
// moves once the stream is back and the task converges to its goal. While the
// base stood, the controller's integrated base command was held within
// lead_max of the measured base velocity (anti-windup): the first command the
// base gets back is at most that, where without it the command had wound up to
// several m/s.
TEST(sim_FaultsBuiltin, AfterALostBaseCommandStreamTheBaseFollowsAgainWithoutAWoundUpCommand) {
  const double t0 = 1.0, lost = 1.0;
  Scenario s = faultScenarioLoaded(faultScenario("  - {kind: base_command_loss, start: 1.0, duration: 1.0}\n", 6.0));
  const double lead = s.controller.base_limits.lead_max[0];
  const FaultRun r = runFaults(s);
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  ASSERT_TRUE(r.allFinite());
  EXPECT_LT(r.baseSpeed(r.row(t0 + lost) - 1), 0.02);  // stopped by the watchdog
  auto command = [](const FaultRun& f, int k) { return std::hypot(f.log.at(k, f.log.base_cmd, 0), f.log.at(k, f.log.base_cmd, 1)); };
  double held = 0;  // the controller's command while the base stood (the last 0.3 s of the loss)
  for (int k = r.row(t0 + lost - 0.3); k < r.row(t0 + lost); ++k) held = std::max(held, command(r, k) - r.baseSpeed(k));
  double moving = 0;
  for (int k = r.row(t0 + lost + 0.05); k < r.row(t0 + lost + 1.5); ++k) moving = std::max(moving, r.baseSpeed(k));
  const int last = r.log.rows() - 1;
  s.controller.base_limits.lead_max = Eigen::Vector2d(1e3, 1e3);  // no anti-windup
  const FaultRun wound = runFaults(s);
  double wound_held = 0;
  for (int k = wound.row(t0 + lost - 0.3); k < wound.row(t0 + lost); ++k)
    wound_held = std::max(wound_held, command(wound, k) - wound.baseSpeed(k));
  std::printf("after base_command_loss (builtin): command ahead of the base by at most %.3f m/s (without the "
              "anti-windup %.3f m/s); base up to %.3f m/s again, final error %.5f m\n",
              held, wound_held, moving, r.positionError(last));
  EXPECT_LE(held, lead + 1e-9);
  EXPECT_GT(wound_held, 3 * lead);  // the test discriminates
  EXPECT_GT(moving, 0.05);                 // it follows again
  EXPECT_LT(r.positionError(last), 5e-3);  // and the task gets there
  EXPECT_LT(r.baseSpeed(last), 0.01);
}

// The same fault reactions on the second shipped robot (the UR5e on the same
// base): the watchdog stops the base, a long dropout gives the counted safe
// output, a frozen odometry stops the base within its bound; nothing non-finite.
TEST(sim_FaultsBuiltin, TheUr5eReactsToEachFaultAsTheDefaultRobotDoes) {
  const test::FaultRobot ur5e = test::ur5eFaultRobot(test::sourcePath("robots/rbkairos_ur5e.yaml"));
  const double t0 = 1.0;
  auto scenario = [&](const std::string& fault, double duration = 3.0) {
    return faultScenarioLoaded(faultScenario(fault, duration, "", ur5e));
  };
  const Scenario s = scenario("");
  ASSERT_EQ(s.model->name, "rbkairos_ur5e");
  {  // base_command_loss
    const FaultRun r = runFaults(scenario("  - {kind: base_command_loss, start: 1.0, duration: 1.5}\n"));
    ASSERT_TRUE(r.allFinite());
    const double v0 = r.baseSpeed(r.row(t0));
    ASSERT_GT(v0, 0.2);
    const PlantConfig& p = s.plant;
    const double a = std::min(p.base_stop_deceleration[0], p.base_stop_deceleration[1]);
    const double t_stop = t0 + p.base_command_timeout + 1.1 * v0 / a + 5 * p.base_time_constant + 0.01;
    double worst = 0;
    for (int k = r.row(t_stop); k < r.row(t0 + 1.5); ++k) worst = std::max(worst, r.baseSpeed(k));
    EXPECT_LT(worst, 0.01) << "v0 = " << v0;
  }
  {  // a long dropout
    const FaultRun r = runFaults(scenario("  - {kind: dropout, start: 1.0, duration: 0.1}\n"));
    ASSERT_TRUE(r.allFinite());
    ASSERT_TRUE(r.result.completed()) << r.result.message;
    const long expected = std::lround((0.1 - s.sensors.stale_timeout) / s.plant.dt);
    EXPECT_NEAR(static_cast<double>(r.result.stale_sensor_cycles), static_cast<double>(expected), 1.0);
    for (int k = r.row(t0 + s.sensors.stale_timeout + 2e-3); k < r.row(t0 + 0.1 - 1e-3); ++k)
      EXPECT_EQ(r.log.at(k, r.log.base_cmd, 0), 0.0) << k;
  }
  {  // a frozen odometry
    const FaultRun r = runFaults(scenario("  - {kind: frozen_odometry, start: 1.0, duration: 0.5}\n"));
    ASSERT_TRUE(r.allFinite());
    ASSERT_TRUE(r.result.completed()) << r.result.message;
    const double v0 = r.baseSpeed(r.row(t0));
    const double travel = std::hypot(r.log.at(r.row(t0 + 0.5), r.log.q, 0) - r.log.at(r.row(t0), r.log.q, 0),
                                     r.log.at(r.row(t0 + 0.5), r.log.q, 1) - r.log.at(r.row(t0), r.log.q, 1));
    const double bound = v0 * (s.sensors.stale_timeout + s.plant.dt + s.plant.base_time_constant) * 1.1 + 0.005;
    std::printf("UR5e faults (builtin): frozen odometry travel %.4f m (bound %.4f)\n", travel, bound);
    EXPECT_LT(travel, bound);
    EXPECT_LT(r.baseSpeed(r.row(t0 + 0.5) - 1), 0.01);
  }
}

}  // namespace
}  // namespace omniwbc
