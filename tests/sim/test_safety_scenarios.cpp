// The Safe Motion Unit must limit the speeds the robot really reaches (issue 15,
// item 4): every shipped safety scenario (whole-body, base and arm mode; the
// Panda and the UR5e), each variant (base_follows_task on,
// the thesis' gains) and both engines, recounted here from the simulated true
// state (the logged q and q-dot of the engine), not from the unit's prediction:
// once a person is within the threshold of a POI, its achieved speed along u
// (an along_motion POI: its whole speed, with u its own direction) stays under
// v_safe of the reflected mass along that u. Also the unit's parts of the
// issue: the measured fallback, the worst-case direction of a still
// along_motion POI, and the refusal of the wheel-joint model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/model/wheel_joints.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"
#ifdef OMNIWBC_TEST_MUJOCO
#include "omniwbc/mujoco/mujoco_engine.hpp"
#endif

namespace omniwbc {
namespace {

/// The achieved POI speeds of a run against their limits, from the log's true state.
struct Achieved {
  long violation_steps = 0;  ///< plant steps x POIs above v_safe while within the threshold
  double max_ratio = 0;      ///< achieved speed along u / v_safe, within the threshold
  double time_within = 0;    ///< s with some POI within the threshold of a person
  std::vector<long> steps;   ///< per POI
  std::vector<double> ratio; ///< per POI
};

Achieved recount(const Simulator& sim) {
  const Model& m = sim.model();
  const Scenario& sc = sim.scenario();
  const SimLog& log = sim.log();
  const auto& pois = sc.safety.setup.pois;
  const double threshold = sc.safety.setup.config.distance_threshold;
  Data d(m);
  TaskSpace ts_base(m, Bodies::Base), ts_arm(m, Bodies::Arm), ts_whole(m, Bodies::Whole);
  auto ws = [&](Bodies b) -> TaskSpace& { return b == Bodies::Base ? ts_base : b == Bodies::Arm ? ts_arm : ts_whole; };
  Matrix6X J(6, m.nv);
  Achieved a;
  a.steps.assign(pois.size(), 0);
  a.ratio.assign(pois.size(), 0.0);
  for (int r = 0; r < log.rows(); ++r) {
    const double t = log.at(r, log.t);
    const Eigen::VectorXd q = log.block(r, log.q), qd = log.block(r, log.qd);
    EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
    EXPECT_EQ(crba(m, d, q), Status::Ok);
    bool near = false;
    for (std::size_t i = 0; i < pois.size(); ++i) {
      const PointOfInterest& p = pois[i];
      const Vec3 pos = d.oMi[p.body].act(p.point);
      double dist = 1e9;
      for (const HumanPath& h : sc.safety.humans) dist = std::min(dist, (h.at(t).head<2>() - pos.head<2>()).norm());
      if (!(dist < threshold)) continue;
      near = true;
      EXPECT_EQ(pointJacobian(m, d, p.body, p.point, J), Status::Ok);
      const Vec3 v = J.topRows<3>() * qd;
      const SmuRow row = smuRow(m, p.body, sc.controller.mode);
      if (row == SmuRow::VehiclePoiArmMoves) continue;  // the base is held: the point does not move
      if (p.along_motion && v.norm() < 1e-9) continue;
      const Vec3 u = p.along_motion ? Vec3(v.normalized()) : Vec3(d.oMi[p.body].R * p.direction.normalized());
      double mass = 0;
      if (reflectedMass(m, d, p.body, p.point, u, ws(smuSelection(row)), mass) != Status::Ok) continue;
      const double v_safe = sc.safety.setup.curves.find(p.primitive, p.region)->speed(mass);
      const double ratio = std::abs(v.dot(u)) / v_safe;
      a.ratio[i] = std::max(a.ratio[i], ratio);
      a.max_ratio = std::max(a.max_ratio, ratio);
      if (ratio > 1.0) {
        ++a.steps[i];
        ++a.violation_steps;
      }
    }
    if (near) a.time_within += sc.plant.dt;
  }
  return a;
}

std::string perPoi(const Simulator& sim, const Achieved& a) {
  std::string s;
  for (std::size_t i = 0; i < a.steps.size(); ++i)
    s += sim.scenario().safety.setup.pois[i].name + ": " + std::to_string(a.ratio[i]) + " (" +
         std::to_string(a.steps[i]) + " steps)  ";
  return s;
}

struct SafetyRun {
  std::unique_ptr<Simulator> sim;
  SimResult result;
  SimMetrics metrics;
  Achieved achieved;
};

SafetyRun runOne(const Scenario& s, const EngineFactory& engine = {}) {
  SafetyRun r;
  r.sim = std::make_unique<Simulator>(s, engine);
  r.result = r.sim->run();
  r.metrics = computeMetrics(*r.sim, r.result);
  r.achieved = recount(*r.sim);
  return r;
}

std::vector<Scenario> variantsOf(const std::string& file) { return loadScenarios(test::sourcePath(file)); }

const char* const kSafetyScenarios[] = {"scenarios/safety/thesis_5_3_base_oscillation.yaml",
                                        "scenarios/safety/whole_body_pois.yaml",
                                        "scenarios/safety/base_corner_approach.yaml",
                                        "scenarios/safety/arm_reach_person.yaml"};  // arm mode, Panda and UR5e

/// What every run must show: it completed, a person did come within the
/// threshold, and no POI exceeded its limit there (the recount, and the
/// simulator's own metric agrees).
void expectUnderTheCurves(const SafetyRun& r, const std::string& what, double min_time_within) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  EXPECT_GT(r.achieved.time_within, min_time_within);
  EXPECT_EQ(r.achieved.violation_steps, 0) << perPoi(*r.sim, r.achieved);
  EXPECT_LE(r.achieved.max_ratio, 1.0) << perPoi(*r.sim, r.achieved);
  EXPECT_EQ(r.metrics.safety_violation_steps, 0);
  EXPECT_LE(r.metrics.max_poi_actual_ratio, 1.0);
  EXPECT_EQ(r.result.safety_faults, 0);
}

TEST(SafetyScenariosAchieved, EveryShippedScenarioAndVariantStaysUnderTheCurvesOnTheBuiltinEngine) {
  for (const char* file : kSafetyScenarios)
    for (const Scenario& s : variantsOf(file)) {
      const SafetyRun r = runOne(s);
      const std::string what = std::string(file) + " [" + s.label() + "]";
      if (std::string(file) == "scenarios/safety/whole_body_pois.yaml" && s.label() == "thesis gains") {
        // The thesis' posture winds up (docs/simulator.md) while the clock is
        // already stopped: the unit's protective stop holds the robot before
        // the person is within the threshold, and the path is not finished.
        SCOPED_TRACE(what);
        EXPECT_GT(r.result.safety_stop_cycles, 1000);
        EXPECT_EQ(r.achieved.violation_steps, 0) << perPoi(*r.sim, r.achieved);
        EXPECT_EQ(r.metrics.safety_violation_steps, 0);
        continue;
      }
      expectUnderTheCurves(r, what, 3.0);
      // Not by stopping: the motion goes on while the person is near.
      EXPECT_GT(r.achieved.max_ratio, 0.3) << what;
      // The protective stop is the exception: brief with the predictable posture
      // (a lag transient), longer with the thesis' gains (their self-motion).
      if (s.label() != "thesis gains") EXPECT_LT(r.result.safety_stop_cycles, 200) << what;
    }
}

TEST(SafetyScenariosAchieved, TheBaseCornerIsWhatLimitsWhenTheBaseCarriesTheMotion) {
  const auto vs = variantsOf("scenarios/safety/base_corner_approach.yaml");
  const SafetyRun r = runOne(vs.front());  // base follows task
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  const auto& pois = r.sim->scenario().safety.setup.pois;
  std::size_t corner = pois.size();
  for (std::size_t i = 0; i < pois.size(); ++i)
    if (pois[i].name == "base_front_right") corner = i;
  ASSERT_LT(corner, pois.size());
  // The corner came close and moved at a good share of its limit, which the
  // unit's prediction now sees: the set point did slow down for it.
  EXPECT_GT(r.achieved.ratio[corner], 0.5);
  EXPECT_LE(r.achieved.ratio[corner], 1.0);
  EXPECT_LT(r.metrics.min_time_rate, 0.9);
  EXPECT_LT(r.metrics.final_position_error_m, 1e-3);  // the motion completes on its path
  // The corner is predicted from the controller's split, not J-bar's (which gave it ~0).
  const SimLog& log = r.sim->log();
  double predicted = 0;
  for (int k = 0; k < log.rows(); ++k)
    predicted = std::max(predicted, log.poiValue(k, static_cast<int>(corner), SimLog::PoiColumn::VDesired));
  EXPECT_GT(predicted, 0.2);
}

TEST(SafetyScenariosAchieved, WithoutTheMeasuredBoundTheThesisGainsExceedTheCurve) {
  // The prediction alone (measured_speed: false) on the thesis' gains: the base
  // moves by the admittance, which the prediction cannot see. The recount
  // catches the excess: this is why the unit takes the measured speed too.
  for (const char* file : {"scenarios/safety/whole_body_pois.yaml", "scenarios/safety/base_corner_approach.yaml"}) {
    Scenario s = variantsOf(file).back();
    ASSERT_EQ(s.label(), "thesis gains");
    s.safety.setup.config.use_measured = false;
    const SafetyRun r = runOne(s);
    EXPECT_GT(r.achieved.violation_steps, 0) << file << ": " << perPoi(*r.sim, r.achieved);
    EXPECT_GT(r.achieved.max_ratio, 1.0) << file;
    EXPECT_GT(r.metrics.safety_violation_steps, 0) << file;  // the simulator's metric sees it too
  }
}

#ifdef OMNIWBC_TEST_MUJOCO
TEST(SafetyScenariosAchieved, EveryShippedScenarioAndVariantStaysUnderTheCurvesOnMujoco) {
  // A few simulated seconds each (the suite must stay short): the part of each
  // scenario where the person comes within the threshold while the robot moves.
  // whole_body_pois [base follows task]: the first POI comes within the threshold at 14.2 s.
  const struct {
    const char* file;
    const char* variant;
    double duration, min_time_within;
  } cases[] = {{"scenarios/safety/thesis_5_3_base_oscillation.yaml", "", 8.0, 0.5},
               {"scenarios/safety/whole_body_pois.yaml", "base follows task", 15.5, 0.5},
               {"scenarios/safety/whole_body_pois.yaml", "thesis gains", 6.0, -1.0},  // the protective-stop case
               {"scenarios/safety/base_corner_approach.yaml", "base follows task", 6.0, 0.5},
               {"scenarios/safety/base_corner_approach.yaml", "thesis gains", 6.0, 0.5},
               {"scenarios/safety/arm_reach_person.yaml", "", 7.0, 3.0}};  // arm mode, both robots
  for (const auto& c : cases)
    for (Scenario s : variantsOf(c.file)) {
      if (*c.variant && s.label() != c.variant) continue;
      s = forEngine(s, EngineKind::Mujoco);
      s.duration = c.duration;
      const SafetyRun r = runOne(s, makeMujocoEngine);
      expectUnderTheCurves(r, std::string(c.file) + " [" + s.label() + "] on MuJoCo", c.min_time_within);
    }
}
#endif

// ---- The unit: the measured bound, the still along_motion POI, the wheel joints.

struct Unit {
  ModelPtr model = shareModel(loadDefaultRobot());
  std::unique_ptr<SafeMotionUnit> smu;
  SafetyRequest req;
  SafetyResponse res;
  explicit Unit(SafetyConfig cfg = {}) {
    smu = std::make_unique<SafeMotionUnit>(model, model->points_of_interest, isoTs15066Curves(), cfg);
    res = smu->makeResponse();
    req.q = Eigen::VectorXd::Zero(model->nv);
    req.q.tail(7) << 0, 0, 0, -2.3, 0, 2.4, 0;
    req.moving = Bodies::Whole;
    req.humans = Eigen::Matrix3Xd(3, 1);
    req.humans.col(0) << 0.6, 0.0, 0.0;  // within the threshold of every POI
  }
  int index(const std::string& name) const {
    for (std::size_t i = 0; i < smu->pois().size(); ++i)
      if (smu->pois()[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

TEST(SafeMotionUnitMeasured, TheMeasuredSpeedReferredToTheNominalTwistBoundsTheScaling) {
  Unit u;
  const int corner = u.index("base_front_right");
  ASSERT_GE(corner, 0);
  // The set point asks for nothing of the base (base rates 0, no twist) but
  // the sensors say the base moves at 0.4 m/s along x at a clock rate of 0.5.
  u.req.base_rates.setZero();
  u.req.measured_rates = Eigen::VectorXd::Zero(u.model->nv);
  u.req.measured_rates[0] = 0.4;
  u.req.time_rate = 0.5;
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  const PoiReport& r = u.res.pois[static_cast<std::size_t>(corner)];
  EXPECT_NEAR(r.v_predicted, 0.0, 1e-12);
  EXPECT_NEAR(r.measured_velocity.x(), 0.4, 1e-12);
  EXPECT_NEAR(r.v_measured, 0.8, 1e-12);  // 0.4 m/s at half the nominal rate
  EXPECT_NEAR(r.v_u, 0.8, 1e-12);
  EXPECT_FALSE(r.worst_case_direction);
  EXPECT_NEAR(r.direction.x(), 1.0, 1e-12);  // along its (measured) motion
  ASSERT_TRUE(r.v_safe < 0.8);
  EXPECT_NEAR(r.scaling, r.v_safe / 0.8, 1e-12);
  EXPECT_LE(u.res.scaling, r.scaling);
  // Without the time rate the measured speed is taken as it is.
  u.req.time_rate = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  EXPECT_NEAR(u.res.pois[static_cast<std::size_t>(corner)].v_u, 0.4, 1e-12);
  // A NaN in the measured rates is a sensor fault: refused, scaling 0 (never
  // the prediction alone); a wrong size: refused.
  u.req.measured_rates[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::NonFinite);
  EXPECT_EQ(u.res.scaling, 0.0);
  u.req.measured_rates = Eigen::VectorXd::Zero(4);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::InvalidSize);
  EXPECT_EQ(u.res.scaling, 0.0);
  // use_measured = false ignores them.
  SafetyConfig cfg;
  cfg.use_measured = false;
  Unit v(cfg);
  v.req.base_rates.setZero();
  v.req.measured_rates = Eigen::VectorXd::Zero(v.model->nv);
  v.req.measured_rates[0] = 0.4;
  ASSERT_EQ(v.smu->evaluate(v.req, v.res), Status::Ok);
  EXPECT_EQ(v.res.pois[static_cast<std::size_t>(corner)].v_u, 0.0);
}

TEST(SafeMotionUnitMeasured, BaseRatesPredictTheCornersWhenTheBaseCarriesTheMotion) {
  // The tool at 0.5 m/s along x, carried by the base (the posture's base rates):
  // the corners move at 0.5 m/s too. J-bar alone (no base rates) gives them a
  // small share of it.
  Unit u;
  const int corner = u.index("base_front_left");
  u.req.twist << 0.5, 0, 0, 0, 0, 0;
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  const double jbar = u.res.pois[static_cast<std::size_t>(corner)].v_u;
  u.req.base_rates << 0.5, 0, 0;
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  EXPECT_NEAR(u.res.pois[static_cast<std::size_t>(corner)].v_u, 0.5, 1e-9);
  EXPECT_LT(jbar, 0.25);
}

TEST(SafeMotionUnitStill, AStillAlongMotionPoiTakesTheDirectionOfItsLargestReflectedMass) {
  Unit u;
  const int left = u.index("base_front_left"), right = u.index("base_front_right");
  const int elbow = u.index("elbow");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  // The arm moves slightly; the base does not (base rates 0): the corners are
  // still, their velocity (1e-3 m/s of numerical or arm-induced motion at most) no direction.
  u.req.twist << 0.001, 0, 0, 0, 0, 0;
  u.req.base_rates.setZero();
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  const PoiReport& a = u.res.pois[static_cast<std::size_t>(left)];
  const PoiReport& b = u.res.pois[static_cast<std::size_t>(right)];
  EXPECT_TRUE(a.worst_case_direction);
  EXPECT_TRUE(b.worst_case_direction);
  // Symmetric corners of a symmetric robot: the same worst-case mass (the old
  // rule gave 142 and 70 kg from the directions of their tiny velocities).
  EXPECT_NEAR(a.reflected_mass, b.reflected_mass, 1e-6 * a.reflected_mass);
  // It is the largest mass over every direction the base can move the corner in.
  Data d(*u.model);
  ASSERT_EQ(forwardKinematics(*u.model, d, u.req.q), Status::Ok);
  ASSERT_EQ(crba(*u.model, d, u.req.q), Status::Ok);
  const PointOfInterest& p = u.smu->pois()[static_cast<std::size_t>(left)];
  TaskSpace ts(*u.model, smuSelection(a.row));
  double largest = 0;
  for (int k = 0; k < 3600; ++k) {
    const double th = 2 * M_PI * k / 3600.0;
    double m = 0;
    ASSERT_EQ(reflectedMass(*u.model, d, p.body, p.point, Vec3(std::cos(th), std::sin(th), 0), ts, m), Status::Ok);
    EXPECT_LE(m, a.reflected_mass * (1 + 1e-9));
    largest = std::max(largest, m);
  }
  EXPECT_GT(largest, a.reflected_mass * (1 - 1e-5));
  // An arm POI: the largest over 3D directions (random sample).
  const PoiReport& e = u.res.pois[static_cast<std::size_t>(elbow)];
  u.req.twist.setZero();
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  ASSERT_TRUE(e.worst_case_direction);
  const PointOfInterest& pe = u.smu->pois()[static_cast<std::size_t>(elbow)];
  TaskSpace tw(*u.model, smuSelection(e.row));
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    double m = 0;
    ASSERT_EQ(reflectedMass(*u.model, d, pe.body, pe.point, dir, tw, m), Status::Ok);
    EXPECT_LE(m, e.reflected_mass * (1 + 1e-9));
  }
  // Above still_speed the POI's own direction is back.
  u.req.twist << 0.0, 0.0, 0.0, 0, 0, 0;
  u.req.base_rates << 0.03, 0, 0;  // 0.03 m/s > still_speed = 0.02
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  EXPECT_FALSE(a.worst_case_direction);
  EXPECT_NEAR(a.direction.x(), 1.0, 1e-6);
  EXPECT_LE(a.reflected_mass, largest * (1 + 1e-9));
}

TEST(SafeMotionUnitStill, EvaluateWithMeasuredRatesAndStillPoisIsAllocationFree) {
  Unit u;
  u.req.base_rates.setZero();
  u.req.measured_rates = Eigen::VectorXd::Constant(u.model->nv, 0.001);
  u.req.time_rate = 0.3;
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  test::AllocationScope scope;
  int refused = 0;
  for (int k = 0; k < 100; ++k) refused += u.smu->evaluate(u.req, u.res) != Status::Ok;
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(refused, 0);
}

TEST(SafeMotionUnitWheelJoints, TheWheelJointModelIsRefusedWithAClearError) {
  const Model m = loadDefaultRobot();
  const Model w = withWheelJoints(m);
  ASSERT_EQ(w.n_base, 7);
  try {
    SafeMotionUnit(shareModel(w), {}, isoTs15066Curves());
    FAIL() << "the wheel-joint model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wheel joints"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("n_base = 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omniwbc
