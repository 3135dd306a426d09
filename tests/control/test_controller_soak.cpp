// The soak test of issue 17 (docs/reliability.md, "Faults in the loop"): 10^6
// cycles of the 1 kHz path on the default robot - Controller::update, the Safe
// Motion Unit's evaluate and the time law it scales - with randomised states,
// set points, people and faults (NaN, inf, 1e308, out-of-range values, stale
// and frozen measurements, spikes, torque readings, watchdog holds and
// resets): every output finite, a non-Ok status always with the safe output
// (the controller's hold, the unit's scaling 0), the clock's rate in [0, 1],
// no allocation.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "omniwbc/control/controller.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc {
namespace {

bool finiteOutput(const ControllerOutput& o) {
  return o.tau.allFinite() && o.base_acceleration.allFinite() && o.base_velocity.allFinite() &&
         o.base_twist.allFinite() && o.wheel_speeds.allFinite() && o.arm_velocity.allFinite() &&
         o.arm_position.allFinite() && o.external_wrench.allFinite() && std::isfinite(o.collision_ratio) &&
         std::isfinite(o.condition) && o.error.x.allFinite() && o.error.xd.allFinite();
}

/// The unit's answer is finite and in range: s in [0, 1], the safe twist s times the request (zero when
/// refused), every POI's figures finite, and an active POI within the threshold has a reflected mass.
bool saneResponse(const SafetyResponse& r, const Vec6& twist) {
  if (!(r.scaling >= 0.0 && r.scaling <= 1.0) || !r.safe_twist.allFinite()) return false;
  if (r.status == Status::Ok ? (r.safe_twist - r.scaling * twist).norm() > 1e-12 * (1.0 + twist.norm())
                             : !r.safe_twist.isZero(0.0))
    return false;
  for (const PoiReport& p : r.pois) {
    if (!std::isfinite(p.reflected_mass) || !std::isfinite(p.v_safe) || !std::isfinite(p.v_u) ||
        !(p.scaling >= 0.0 && p.scaling <= 1.0) || std::isnan(p.distance) || !p.velocity.allFinite())
      return false;
    if (r.status == Status::Ok && p.active && p.within_threshold && p.row != SmuRow::VehiclePoiArmMoves && !(p.reflected_mass > 0.0))
      return false;
  }
  return true;
}

TEST(control_Soak, MillionCyclesWithRandomFaultsGiveNoNaNAndNoAllocation) {
  constexpr long kCycles = 1000000;
  auto model = shareModel(loadDefaultRobot());
  const Model& m = *model;
  ControllerConfig cfg;
  cfg.mode = Bodies::Whole;
  cfg.observer.enabled = true;  // the observer and the detectors run too
  cfg.observer.detection = true;
  cfg.base_limits.v_max = Eigen::Vector3d(1.0, 1.0, 1.5);
  cfg.base_limits.a_max = Eigen::Vector3d(2.0, 2.0, 3.0);
  Controller ctl(model, cfg);
  // Everything the loop uses is built here.
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nv);
  q0.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(m.nv), q_prev = q0, qd_prev = qd;
  Eigen::VectorXd tau_meas = Eigen::VectorXd::Zero(m.nv);
  ASSERT_EQ(ctl.update(q0, qd, DesiredPose{}), Status::Ok);
  const Vec3 p0 = ctl.data().oMf[ctl.config().frame].p;
  const Eigen::Quaterniond R0(ctl.data().oMf[ctl.config().frame].R);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pick(0.0, 1.0);
  std::uniform_int_distribution<int> entry(0, m.nv - 1);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double absurd[] = {nan, inf, -inf, 1e308, -1e308, 1e7, -2e6, 1e-310};
  std::uniform_int_distribution<int> which_absurd(0, 7);
  // The safety unit on the robot file's POIs, two people, and the clock it scales.
  SafeMotionUnit smu(model, m.points_of_interest, isoTs15066Curves());
  SafetyResponse answer = smu.makeResponse();
  SafetyRequest request;
  request.q = q0;
  request.measured_rates = qd;
  request.humans.resize(3, 2);
  TimeScaling clock(smu.config().max_rate_change);
  ASSERT_FALSE(m.points_of_interest.empty());

  long not_finite = 0, unsafe_fault = 0, faults = 0, holds = 0;
  long insane_answer = 0, unsafe_refusal = 0, refusals = 0, limited = 0, bad_clock = 0, bad_hold = 0;
  std::size_t allocations = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  {
    test::AllocationScope scope;
    for (long k = 0; k < kCycles; ++k) {
      const double r = pick(rng);
      // The state: near the start pose, or a fault of the sensing path.
      if (r < 0.02) {  // stale: the previous measurement again
        q = q_prev;
        qd = qd_prev;
      } else {
        for (int i = 0; i < m.nv; ++i) {
          q[i] = q0[i] + 0.3 * u(rng);
          qd[i] = 0.5 * u(rng);
        }
        if (r < 0.04) {  // frozen odometry: the base's entries held
          q.head<3>() = q_prev.head<3>();
          qd.head<3>() = qd_prev.head<3>();
        } else if (r < 0.06) {  // a spike of any size on one entry
          (pick(rng) < 0.5 ? q : qd)[entry(rng)] += std::pow(10.0, 4 * u(rng)) * u(rng);
        } else if (r < 0.08) {  // a non-finite or absurd value
          (pick(rng) < 0.5 ? q : qd)[entry(rng)] = absurd[which_absurd(rng)];
        }
      }
      // The set point: random around the start, sometimes broken.
      DesiredPose d;
      d.p = p0 + 0.3 * Vec3(u(rng), u(rng), u(rng));
      d.q = (R0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * u(rng), Vec3(u(rng), u(rng), u(rng) + 2).normalized())));
      d.v = 0.2 * Vec3(u(rng), u(rng), u(rng));
      d.w = 0.2 * Vec3(u(rng), u(rng), u(rng));
      const double rs = pick(rng);
      if (rs < 0.005) d.p[entry(rng) % 3] = absurd[which_absurd(rng)];
      else if (rs < 0.01) d.q.coeffs().setZero();
      else if (rs < 0.015) d.a[entry(rng) % 3] = absurd[which_absurd(rng)];
      else if (rs < 0.02) d.q.coeffs() *= 3.0;  // not unit
      // The torque sensors: the last command, sometimes biased or broken.
      tau_meas = ctl.output().tau;
      const double rt = pick(rng);
      if (rt < 0.01) tau_meas[entry(rng)] += 50 * u(rng);
      else if (rt < 0.015) tau_meas[entry(rng)] = absurd[which_absurd(rng)];
      ctl.setMeasuredTorque(tau_meas);
      // The caller's watchdog and restarts.
      const double rw = pick(rng);
      if (rw < 0.002) {
        ctl.holdSafe("soak: stale joint state");
        ++holds;
      } else if (rw < 0.004) {
        ctl.holdSafe("soak: stale odometry", q, qd);
        ++holds;
      } else if (rw < 0.0045) {
        ctl.reset(q, qd);
        ctl.clearCollision();
      }
      if (rw < 0.004 && (!finiteOutput(ctl.output()) || !ctl.output().safe_output ||
                         !ctl.output().base_velocity.isZero(0.0)))
        ++bad_hold;  // the hold itself: finite, flagged, the base command zero
      const Status s = ctl.update(q, qd, d);
      const ControllerOutput& o = ctl.output();
      if (!finiteOutput(o)) ++not_finite;
      if (s != Status::Ok) {
        ++faults;
        if (!o.safe_output || o.base_velocity != Eigen::Vector3d::Zero()) ++unsafe_fault;
      }
      // The safety unit on the same state: the desired twist (sometimes absurd), people near or far
      // (sometimes at a broken position), the measured rates and the clock's rate.
      request.q = q;
      request.measured_rates = qd;
      request.moving = Bodies::Whole;
      request.twist << d.v, d.w;
      if (rs >= 0.02 && rs < 0.025) request.twist[entry(rng) % 6] = absurd[which_absurd(rng)];
      for (int h = 0; h < 2; ++h) request.humans.col(h) = p0 + Vec3(3.0 * u(rng), 3.0 * u(rng), 0.0);
      if (pick(rng) < 0.01) request.humans(entry(rng) % 3, entry(rng) % 2) = absurd[which_absurd(rng)];
      request.time_rate = clock.rate();
      const Status ss = smu.evaluate(request, answer);
      if (!saneResponse(answer, request.twist)) ++insane_answer;
      if (ss != Status::Ok) {
        ++refusals;
        if (answer.scaling != 0.0) ++unsafe_refusal;
      } else if (answer.scaling < 1.0) {
        ++limited;
      }
      clock.step(1e-3, answer.scaling);
      if (!(clock.rate() >= 0.0 && clock.rate() <= 1.0) || !std::isfinite(clock.tau())) ++bad_clock;
      q_prev = q;
      qd_prev = qd;
    }
    allocations = scope.count();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  RecordProperty("cycles", std::to_string(kCycles));
  RecordProperty("faulted_cycles", std::to_string(faults));
  RecordProperty("wall_seconds", std::to_string(wall));
  std::printf("soak: %ld cycles in %.1f s, %ld with a non-Ok status, %ld watchdog holds; safety unit: %ld refused, "
              "%ld limited\n", kCycles, wall, faults, holds, refusals, limited);
  EXPECT_EQ(not_finite, 0);
  EXPECT_EQ(unsafe_fault, 0);
  EXPECT_EQ(insane_answer, 0);
  EXPECT_EQ(unsafe_refusal, 0);
  EXPECT_EQ(bad_clock, 0);
  EXPECT_EQ(bad_hold, 0);
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(faults, kCycles / 50);  // the faults did reach the controller
  EXPECT_LT(faults, kCycles / 2);   // and most cycles ran the law
  EXPECT_GT(refusals, kCycles / 50);  // the broken requests did reach the unit
  EXPECT_GT(limited, kCycles / 10);   // and people near enough made it limit the speed
}

}  // namespace
}  // namespace omniwbc
