// Faults in the loop on the MuJoCo engine (docs/reliability.md): the same
// faults and reactions as on the built-in engine (tests/sim/test_faults.cpp),
// the watchdog acting on MuJoCo's wheel servos.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omniwbc/core/error.hpp"
#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "sim/fault_runs.hpp"

namespace omniwbc {
namespace {

using test::FaultRun;
using test::faultScenario;
using test::faultScenarioLoaded;
using test::runFaults;

FaultRun runMujoco(const std::string& faults, double duration, const std::string& extra = "") {
  return runFaults(forEngine(faultScenarioLoaded(faultScenario(faults, duration, extra)), EngineKind::Mujoco),
                   makeMujocoEngine);
}

TEST(mujoco_Faults, LostBaseCommandStreamStopsTheWheelsByTheWatchdog) {
  const double t0 = 1.0, lost = 1.2;
  const std::string loss = "  - {kind: base_command_loss, start: 1.0, duration: 1.2}\n";
  const FaultRun r = runMujoco(loss, 2.2);
  ASSERT_TRUE(r.allFinite());
  const Scenario s = forEngine(faultScenarioLoaded(faultScenario("")), EngineKind::Mujoco);
  const double v0 = r.baseSpeed(r.row(t0));
  ASSERT_GT(v0, 0.2);
  // The timeout, the ramp v0 / a, then the wheel servos' lag (five time constants).
  const PlantConfig& p = s.plant;
  const double a = std::min(p.base_stop_deceleration[0], p.base_stop_deceleration[1]);
  const double t_stop = t0 + p.base_command_timeout + 1.1 * v0 / a + 5 * s.mujoco.model.wheel_time_constant + 0.01;
  ASSERT_LT(t_stop, t0 + lost);
  double worst = 0;
  for (int k = r.row(t_stop); k < r.row(t0 + lost); ++k) worst = std::max(worst, r.baseSpeed(k));
  EXPECT_LT(worst, 0.01) << "v0 = " << v0;
  double t_rest = -1;
  for (int k = r.row(t0 + lost) - 1; k > r.row(t0) && r.baseSpeed(k) < 0.01; --k) t_rest = k * r.dt;
  std::printf("base_command_loss (mujoco): v0 %.3f m/s, bound %.3f s, at rest after %.3f s, worst %.4f m/s\n", v0,
              t_stop - t0, t_rest - t0, worst);
  const FaultRun off = runMujoco(loss, 2.2, "plant: {base_command_timeout: 100}\n");
  EXPECT_GT(off.baseSpeed(off.row(t_stop)), 0.5 * v0);
}

TEST(mujoco_Faults, LongDropoutGivesTheSafeOutputUntilFreshData) {
  const double t0 = 1.0, d = 0.1;
  const FaultRun r = runMujoco("  - {kind: dropout, start: 1.0, duration: 0.1}\n", 1.5);
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  const double timeout = SensorModel{}.stale_timeout;
  EXPECT_NEAR(static_cast<double>(r.result.stale_sensor_cycles), (d - timeout) / 1e-3, 1.0);
  for (int k = r.row(t0 + timeout + 2e-3); k < r.row(t0 + d - 1e-3); ++k) {
    EXPECT_EQ(r.log.at(k, r.log.safe), 1.0) << k;
    EXPECT_EQ(r.log.at(k, r.log.wheel_cmd, 0), 0.0) << k;
  }
  for (int k = r.row(t0 + d + 2e-3); k < r.log.rows(); ++k) ASSERT_EQ(r.log.at(k, r.log.safe), 0.0) << k;
}

TEST(mujoco_Faults, SpikesAreBoundedOrRefused) {
  const FaultRun ref = runMujoco("", 1.5);
  const FaultRun r =
      runMujoco("  - {kind: spike, start: 0.5, joint: panda_joint2, q: 0.2, qd: 2, period: 0.05, duration: 0.5}\n", 1.5);
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  double dev = 0;
  for (int k = 0; k < r.log.rows(); ++k) dev = std::max(dev, std::abs(r.positionError(k) - ref.positionError(k)));
  EXPECT_LT(dev, 0.001);  // the built-in engine's bound (tests/sim/test_faults.cpp)
  std::printf("spikes (mujoco): error deviation %.5f m\n", dev);
  const FaultRun absurd =
      runMujoco("  - {kind: spike, start: 0.5, joint: panda_joint2, q: 1e7, period: 0.1, duration: 0.5}\n", 1.5);
  ASSERT_TRUE(absurd.allFinite());
  EXPECT_EQ(absurd.result.safe_output_cycles, 5);
  EXPECT_EQ(absurd.result.end_time, ref.result.end_time);
}

// MuJoCo gives no applied-torque reading (the observer's input): a torque_bias
// fault is refused there rather than ignored (review: it did nothing on MuJoCo).
TEST(mujoco_Faults, ATorqueBiasIsRefusedOnAnEngineWithoutTorqueReadings) {
  const Scenario s = faultScenarioLoaded(
      faultScenario("  - {kind: torque_bias, start: 0.5, duration: 1.0, joint: panda_joint4, value: 5}\n"));
  try {
    Simulator sim(forEngine(s, EngineKind::Mujoco), makeMujocoEngine);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("torque_bias needs the engine's applied joint torques"), std::string::npos)
        << e.what();
  }
}


// A frozen odometry on MuJoCo (the wheel odometry holds): after the stale
// timeout the safe output stops the wheels; the chassis travels at most
// v0 (timeout + a wheel time constant, with margin) past the freeze and comes to rest.
TEST(mujoco_Faults, FrozenOdometryStopsTheBaseWithinABoundedDistance) {
  const double t0 = 1.0, d = 0.5;
  const FaultRun r = runMujoco("  - {kind: frozen_odometry, start: 1.0, duration: 0.5}\n", 2.0);
  ASSERT_TRUE(r.allFinite());
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  const Scenario s = forEngine(faultScenarioLoaded(faultScenario("")), EngineKind::Mujoco);
  const double v0 = r.baseSpeed(r.row(t0));
  ASSERT_GT(v0, 0.2);
  EXPECT_NEAR(static_cast<double>(r.result.stale_sensor_cycles), (d - s.sensors.stale_timeout) / s.plant.dt, 1.0);
  const double travel = std::hypot(r.log.at(r.row(t0 + d), r.log.q, 0) - r.log.at(r.row(t0), r.log.q, 0),
                                   r.log.at(r.row(t0 + d), r.log.q, 1) - r.log.at(r.row(t0), r.log.q, 1));
  const double bound = v0 * (s.sensors.stale_timeout + s.plant.dt + 5 * s.mujoco.model.wheel_time_constant) * 1.2 + 0.01;
  std::printf("frozen odometry (mujoco): v0 %.3f m/s, travel %.4f m (bound %.4f), speed at the end of the freeze %.4f m/s\n",
              v0, travel, bound, r.baseSpeed(r.row(t0 + d) - 1));
  EXPECT_LT(travel, bound);
  EXPECT_LT(r.baseSpeed(r.row(t0 + d) - 1), 0.02);
}

}  // namespace
}  // namespace omniwbc
