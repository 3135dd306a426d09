// The generalized Safe Motion Unit: reflected masses of every Table 2.1 row
// against impulse responses, the ISO/TS 15066 curves against hand-computed
// values, tabulated curves, Algorithm 1 over a list of POIs, bad input, and
// the simulated scenarios of thesis 5.3 and of the whole body.
#include <gtest/gtest.h>

#include <random>

#include <cmath>

#include "omniwbc/io/safety_files.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/sim/plant.hpp"
#include "sim/scenario_runs.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Eigen::VectorXd ready(const Model& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q.head<3>() << 0.3, -0.2, 0.7;
  q.tail(7) << 0.2, -0.5, 0.1, -2.0, 0.3, 1.7, 0.5;
  return q;
}

PointOfInterest poiOn(const Model& m, const std::string& frame, const Vec3& p, const Vec3& u) {
  const Frame& f = m.frames[m.frameId(frame)];
  PointOfInterest poi;
  poi.name = frame;
  poi.body = f.body;
  poi.point = f.placement.act(p);
  poi.direction = f.placement.R * u.normalized();
  poi.region = BodyRegion::Chest;
  return poi;
}

double reflected(const Model& m, const Eigen::VectorXd& q, const PointOfInterest& poi, Bodies moving, SmuRow* row) {
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  EXPECT_EQ(crba(m, d, q), Status::Ok);
  *row = smuRow(m, poi.body, moving);
  TaskSpace ts(m, smuSelection(*row));
  double mass = 0;
  EXPECT_EQ(reflectedMass(m, d, poi.body, poi.point, d.oMi[poi.body].R * poi.direction, ts, mass), Status::Ok);
  return mass;
}

/// Velocity change along u of the point after a short push F u for dt in the
/// plant (base by torque, or locked), minus the motion without the push.
double impulseResponse(const Model& m, const Eigen::VectorXd& q, const PointOfInterest& poi, BaseDrive drive) {
  PlantConfig pc;
  pc.dt = 1e-6;
  pc.base_drive = drive;
  pc.torque_limits = false;
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  const Vec3 u = d.oMi[poi.body].R * poi.direction;
  Vec6 F = Vec6::Zero();
  F.head<3>() = 1000.0 * u;  // 1000 N for 1 us: an impulse of 1e-3 N s
  Eigen::VectorXd tau_ext(m.nv);
  EXPECT_EQ(wrenchTorques(m, d, poi.body, poi.point, F, tau_ext), Status::Ok);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Plant pushed(shareModel(m), pc), free(shareModel(m), pc);
  EXPECT_EQ(pushed.reset(q, zero), Status::Ok);
  EXPECT_EQ(free.reset(q, zero), Status::Ok);
  EXPECT_EQ(pushed.step(zero, Eigen::Vector3d::Zero(), tau_ext), Status::Ok);
  EXPECT_EQ(free.step(zero, Eigen::Vector3d::Zero(), zero), Status::Ok);
  Matrix6X J(6, m.nv);
  EXPECT_EQ(pointJacobian(m, d, poi.body, poi.point, J), Status::Ok);
  return u.dot(J.topRows<3>() * (pushed.qd() - free.qd()));
}

TEST(ReflectedMass, ArmRowsMatchTheImpulseResponseOfTheForwardDynamics) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q = ready(m);
  for (const auto& [frame, p, u] : {std::tuple{"panda_tcp", Vec3(0, 0, 0), Vec3(1, 0, 0)},
                                    std::tuple{"panda_link4", Vec3(0.05, 0, 0), Vec3(0, 1, 1)},
                                    std::tuple{"panda_link6", Vec3(0, 0, 0.03), Vec3(1, -1, 0.5)}}) {
    const PointOfInterest poi = poiOn(m, frame, p, u);
    SmuRow row;
    // Arm and vehicle move: the whole-body M and J_b.
    const double m_both = reflected(m, q, poi, Bodies::Whole, &row);
    EXPECT_EQ(row, SmuRow::ArmPoiBothMove);
    EXPECT_NEAR(impulseResponse(m, q, poi, BaseDrive::Torque), 1e-3 / m_both, 1e-6 * 1e-3 / m_both) << frame;
    // Only the arm moves (the base held): M_a and J_a.
    const double m_arm = reflected(m, q, poi, Bodies::Arm, &row);
    EXPECT_EQ(row, SmuRow::ArmPoiArmMoves);
    EXPECT_NEAR(impulseResponse(m, q, poi, BaseDrive::Locked), 1e-3 / m_arm, 1e-6 * 1e-3 / m_arm) << frame;
    EXPECT_GE(m_arm, m_both - 1e-9);  // holding the base can only add mass
  }
}

/// The robot with its arm locked is one rigid body on the planar base: its
/// inertia about V from the links (mass, COM, I_zz), independent of CRBA.
Eigen::Matrix3d planarRigidBody(const Model& m, const Data& d) {
  double mass = 0, Izz = 0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  const Vec3 o = d.oMi[Model::kChassisBody].p;
  for (int b = 0; b < m.nv; ++b) {
    const Inertia& in = m.body_inertia[b];
    if (in.mass == 0) continue;
    const Vec3 c = d.oMi[b].act(in.com) - o;
    const Mat3 I = d.oMi[b].R * in.I_com * d.oMi[b].R.transpose();
    mass += in.mass;
    first += in.mass * c.head<2>();
    Izz += I(2, 2) + in.mass * c.head<2>().squaredNorm();
  }
  Eigen::Matrix3d M;
  M << mass, 0, -first.y(), 0, mass, first.x(), -first.y(), first.x(), Izz;
  return M;
}

TEST(ReflectedMass, VehicleRowsAreTheWholeRobotAsOneRigidBodyOnThePlanarBase) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q = ready(m);
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  const Eigen::Matrix3d Mp = planarRigidBody(m, d);
  for (const auto& [frame, p, u, moving, expected] :
       {std::tuple{"rbkairos_chassis", Vec3(0.34, 0.31, 0), Vec3(1, 0, 0), Bodies::Base, SmuRow::VehiclePoiVehicleMoves},
        std::tuple{"rbkairos_chassis", Vec3(-0.34, 0.31, 0), Vec3(1, 2, 0), Bodies::Whole, SmuRow::VehiclePoiBothMove},
        std::tuple{"panda_tcp", Vec3(0, 0, 0), Vec3(0, 1, 0), Bodies::Base, SmuRow::ArmPoiVehicleMoves}}) {
    const PointOfInterest poi = poiOn(m, frame, p, u);
    SmuRow row;
    const double m_u = reflected(m, q, poi, moving, &row);
    EXPECT_EQ(row, expected);
    // A planar impulse at the point: J_planar = [1 0 -r_y; 0 1 r_x] (r from V's origin, in S).
    const Vec3 u_S = d.oMi[poi.body].R * poi.direction;
    const Vec3 r = d.oMi[poi.body].act(poi.point) - d.oMi[Model::kChassisBody].p;
    Eigen::Matrix<double, 2, 3> Jp;
    Jp << 1, 0, -r.y(), 0, 1, r.x();
    const Eigen::Vector2d uh = u_S.head<2>();
    const double inv = uh.dot(Jp * Mp.inverse() * Jp.transpose() * uh);
    EXPECT_NEAR(m_u, 1.0 / inv, 1e-9 * m_u) << toString(row);
  }
  // No SMU: a vehicle point while only the arm moves does not move at all.
  EXPECT_EQ(smuRow(m, Model::kChassisBody, Bodies::Arm), SmuRow::VehiclePoiArmMoves);
}

TEST(SafetyCurves, IsoCurvesAreFOverTheRootOfReducedMassTimesStiffness) {
  // Hand-computed: chest, m = 10 kg: mu = 1 / (1/40 + 1/10) = 8 kg,
  // v = 140 / sqrt(8 * 25000) = 0.31305 m/s; hand, m = 1 kg: mu = 0.375 kg,
  // v = 140 / sqrt(0.375 * 75000) = 140 / 167.705 = 0.83480 m/s.
  EXPECT_NEAR(SafetyCurve::iso(BodyRegion::Chest).speed(10.0), 0.31305, 1e-5);
  EXPECT_NEAR(SafetyCurve::iso(BodyRegion::Hand).speed(1.0), 0.83480, 1e-5);
  EXPECT_NEAR(SafetyCurve::iso(BodyRegion::Chest, 2.0).speed(10.0), 2 * 0.31305, 2e-5);  // transient: twice the force
  EXPECT_EQ(SafetyCurve::iso(BodyRegion::Chest).speed(0.0), 0.0);
  EXPECT_EQ(SafetyCurve::iso(BodyRegion::Chest).speed(NAN), 0.0);
  EXPECT_THROW(SafetyCurve::iso(BodyRegion::Chest, 2.5), Error);  // transient factor outside [1, 2]
  EXPECT_FALSE(bodyRegionFromName("elbow"));
  for (int i = 0; i < kBodyRegionCount; ++i)  // every region has its ISO row and its name reads back
    EXPECT_EQ(bodyRegionFromName(toString(static_cast<BodyRegion>(i))), static_cast<BodyRegion>(i));
  const SafetyCurveSet set = isoTs15066Curves();
  EXPECT_EQ(set.curves().size(), 12u);
  ASSERT_NE(set.find(ContactPrimitive::Edge, BodyRegion::LowerLeg), nullptr);  // Any matches every primitive
  for (const SafetyCurve& c : set.curves())
    for (double mass = 0.5; mass < 500; mass *= 1.3) EXPECT_LE(c.speed(mass * 1.3), c.speed(mass)) << c.name;
}

TEST(SafetyCurves, TablesInterpolateMonotonicallyAndBadTablesAreRefused) {
  const SafetyCurve c = SafetyCurve::table({1, 2, 5, 10, 40}, {1.2, 1.0, 0.5, 0.45, 0.2}, "t");
  for (double m : {1.0, 2.0, 5.0, 10.0, 40.0}) EXPECT_GT(c.speed(m), 0);
  EXPECT_NEAR(c.speed(5.0), 0.5, 1e-12);
  double prev = c.speed(0.5);
  EXPECT_EQ(prev, 1.2);
  for (double m = 0.5; m < 100; m += 0.01) {
    const double v = c.speed(m);
    EXPECT_LE(v, prev + 1e-12) << m;
    prev = v;
  }
  EXPECT_NEAR(c.speed(160.0), 0.2 * std::sqrt(40.0 / 160.0), 1e-12);  // the same energy beyond the table
  auto message = [](std::vector<double> m, std::vector<double> v) {
    try {
      SafetyCurve::table(m, v, "curve 'x'");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({1, 2, 3}, {1.0, 1.1, 0.5}).find("increases with the mass"), std::string::npos);
  EXPECT_NE(message({1, 3, 2}, {1.0, 0.9, 0.5}).find("sorted"), std::string::npos);
  EXPECT_NE(message({1, 2}, {1.0, -0.5}).find("positive"), std::string::npos);
  EXPECT_NE(message({1}, {1.0}).find("at least 2"), std::string::npos);
  EXPECT_NE(message({1, 2, 3}, {1.0, 1.1, 0.5}).find("curve 'x'"), std::string::npos);
  // The same through a file.
  const std::string bad = "curves:\n  - {name: c, region: hand, primitive: edge, points: [[1, 0.5], [2, 0.7]]}\n";
  try {
    loadSafetyCurvesYaml(bad, "curves.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("curves.yaml:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("increases with the mass"), std::string::npos) << e.what();
  }
  const SafetyCurveSet set = loadSafetyCurvesYaml(
      "iso_default: true\ncurves:\n  - {name: c, region: hand, primitive: edge, points: [[1, 0.7], [2, 0.5]]}\n", "c.yaml");
  EXPECT_NEAR(set.find(ContactPrimitive::Edge, BodyRegion::Hand)->speed(1.5), 0.6, 0.05);
  EXPECT_EQ(set.find(ContactPrimitive::Sphere, BodyRegion::Hand)->name, "iso_ts_15066/hand");  // falls back on ISO
}

struct Unit {
  Model model = loadDefaultRobot();
  std::unique_ptr<SafeMotionUnit> smu;
  SafetyResponse res;
  SafetyRequest req;
  explicit Unit(SafetyConfig cfg = {}) {
    smu = std::make_unique<SafeMotionUnit>(shareModel(model), model.points_of_interest, isoTs15066Curves(), cfg);
    res = smu->makeResponse();
    req.q = ready(model);
    req.moving = Bodies::Whole;
    req.twist << 0.5, 0, 0, 0, 0, 0;
  }
  void personAt(double x, double y) {
    req.humans.resize(3, 1);
    req.humans.col(0) << x, y, 1.0;
  }
};

TEST(SafeMotionUnit, ScalesToTheMostConservativeActivePoi) {
  Unit u;
  u.personAt(50, 50);  // far away: nothing is limited
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  EXPECT_EQ(u.res.scaling, 1.0);
  EXPECT_EQ(u.res.limiting_poi, -1);
  for (const PoiReport& r : u.res.pois) EXPECT_FALSE(r.active);
  // Next to the tool: every POI within reach is active; the scaling brings the
  // worst one exactly to its safe speed and no active POI above it.
  Data d(u.model);
  EXPECT_EQ(forwardKinematics(u.model, d, u.req.q), Status::Ok);
  const Vec3 tool = d.oMf[u.model.tool_frame].p;
  u.personAt(tool.x() + 0.3, tool.y());
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  ASSERT_GE(u.res.limiting_poi, 0);
  ASSERT_LT(u.res.scaling, 1.0);
  const PoiReport& worst = u.res.pois[u.res.limiting_poi];
  EXPECT_NEAR(u.res.scaling * worst.v_u, worst.v_safe, 1e-12);
  for (const PoiReport& r : u.res.pois) {
    if (r.active) EXPECT_LE(u.res.scaling * r.v_u, r.v_safe * (1 + 1e-12));
    if (r.row != SmuRow::VehiclePoiArmMoves) {
      EXPECT_GT(r.reflected_mass, 0);
      EXPECT_NEAR(r.v_safe, SafetyCurve::iso(u.smu->pois()[&r - &u.res.pois[0]].region).speed(r.reflected_mass), 1e-12);
    }
  }
  EXPECT_LT((u.res.safe_twist - u.res.scaling * u.req.twist).norm(), 1e-15);
  // The POI velocity is the Jacobian times the desired joint rates: the tool's equals the twist.
  EXPECT_NEAR((u.res.pois[0].velocity - u.req.twist.head<3>()).norm(), 0, 1e-6);
}

TEST(SafeMotionUnit, ActivationHasALookAheadAndAHysteresis) {
  SafetyConfig cfg;
  cfg.distance_threshold = 1.0;
  cfg.hysteresis = 0.2;
  cfg.approach_speed = 1.0;
  cfg.max_rate_change = 2.0;  // look-ahead 0.5 m: active from 1.5 m
  Unit u(cfg);
  EXPECT_DOUBLE_EQ(u.smu->config().lookahead(), 0.5);
  // The POI's own speed adds its look-ahead: at 0.4 m/s, 0.2 m more.
  u.req.twist << 0.4, 0, 0, 0, 0, 0;
  u.personAt(0, 0);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  EXPECT_NEAR(u.res.pois[0].lookahead, 0.5 + 0.4 / 2.0, 1e-9);
  u.smu->reset();
  u.req.twist.setZero();  // below: the person's look-ahead alone
  Data d(u.model);
  EXPECT_EQ(forwardKinematics(u.model, d, u.req.q), Status::Ok);
  const Vec3 tool = d.oMf[u.model.tool_frame].p;
  auto activeAt = [&](double dist) {
    u.personAt(tool.x(), tool.y() + dist);
    EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
    return u.res.pois[0].active;
  };
  EXPECT_FALSE(activeAt(1.6));
  EXPECT_TRUE(activeAt(1.45));
  EXPECT_TRUE(u.res.pois[0].within_threshold == false);
  EXPECT_TRUE(activeAt(1.65));   // stays on within the hysteresis
  EXPECT_FALSE(activeAt(1.75));  // off beyond it
  EXPECT_TRUE(activeAt(0.9));
  EXPECT_TRUE(u.res.pois[0].within_threshold);
}

TEST(SafeMotionUnit, NoSmuRowAndBadInput) {
  Unit u;
  u.personAt(0.5, 0.0);
  u.req.moving = Bodies::Arm;
  ASSERT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  for (std::size_t i = 0; i < u.res.pois.size(); ++i)
    if (u.model.points_of_interest[i].body <= Model::kChassisBody) {
      EXPECT_EQ(u.res.pois[i].row, SmuRow::VehiclePoiArmMoves);
      EXPECT_EQ(u.res.pois[i].v_u, 0.0);
      EXPECT_EQ(u.res.pois[i].scaling, 1.0);
    }
  u.req.q[4] = NAN;
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::NonFinite);
  EXPECT_EQ(u.res.scaling, 0.0);  // bad input: stop
  u.req.q = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::InvalidSize);
  EXPECT_EQ(u.res.scaling, 0.0);
  // Construction errors name the POI.
  const Model& m = u.model;
  PointOfInterest bad = m.points_of_interest[0];
  bad.body = 99;
  EXPECT_THROW(SafeMotionUnit(shareModel(m), {bad}, isoTs15066Curves()), Error);
  bad = m.points_of_interest[0];
  bad.along_motion = false;
  bad.direction.setZero();
  try {
    SafeMotionUnit(shareModel(m), {bad}, isoTs15066Curves());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("point of interest 'tool'"), std::string::npos) << e.what();
  }
  SafetyCurveSet only;
  only.add(SafetyCurve::iso(BodyRegion::Hand));
  EXPECT_THROW(SafeMotionUnit(shareModel(m), {m.points_of_interest[0]}, only), Error);  // no chest curve
}

TEST(SafeMotionUnit, AbsurdRequestsStopAndNoAnswerIsSafeWithoutFiniteMasses) {
  // Issue 17: a twist of 1e155 m/s gave s = 1 and "safe" with null reflected masses.
  Unit u;
  u.personAt(0.5, 0.0);
  for (const double big : {1e155, 1e4}) {
    u.req.twist << big, 0, 0, 0, 0, 0;
    EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::OutOfRange) << big;
    EXPECT_EQ(u.res.scaling, 0.0);
    EXPECT_TRUE(u.res.safe_twist.isZero(0.0));
  }
  u.req.twist << 0.5, 0, 0, 0, 0, 0;
  u.personAt(1e300, 0.0);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::OutOfRange);
  u.personAt(0.5, 0.0);
  u.req.measured_rates = Eigen::VectorXd::Constant(u.model.nv, 1e200);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::OutOfRange);
  u.req.measured_rates.resize(0);
  // Fuzzed requests, magnitudes from 1e-3 to 1e300: the answer is a stop with a
  // status, or s in [0, 1] with every active POI's mass, speed and limit finite
  // and every POI within the threshold at most at its safe speed.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> expo(-3, 300), sign(-1, 1), unit(0, 1);
  auto value = [&] { return (sign(rng) < 0 ? -1 : 1) * std::pow(10.0, unit(rng) < 0.8 ? expo(rng) / 100 : expo(rng)); };
  int stops = 0, answers = 0;
  for (int k = 0; k < 20000; ++k) {
    u.smu->reset();
    u.req.q = ready(u.model);
    for (int j = 0; j < 6; ++j) u.req.twist[j] = unit(rng) < 0.5 ? value() : 0.0;
    if (unit(rng) < 0.3) u.req.q[static_cast<Eigen::Index>(rng() % u.model.nv)] = value();
    u.personAt(value(), value());
    const Status st = u.smu->evaluate(u.req, u.res);
    if (st != Status::Ok) {
      ++stops;
      ASSERT_EQ(u.res.scaling, 0.0) << k;
      ASSERT_TRUE(u.res.safe_twist.isZero(0.0)) << k;
      continue;
    }
    ++answers;
    ASSERT_GE(u.res.scaling, 0.0) << k;
    ASSERT_LE(u.res.scaling, 1.0) << k;
    ASSERT_TRUE(u.res.safe_twist.allFinite()) << k;
    for (const PoiReport& r : u.res.pois) {
      if (!r.active || r.row == SmuRow::VehiclePoiArmMoves) continue;
      ASSERT_TRUE(std::isfinite(r.reflected_mass) && r.reflected_mass > 0) << k;
      ASSERT_TRUE(std::isfinite(r.v_u) && std::isfinite(r.v_safe)) << k;
      if (r.within_threshold) ASSERT_LE(u.res.scaling * r.v_u, r.v_safe * (1 + 1e-9) + 1e-12) << k;
    }
  }
  EXPECT_GT(stops, 1000);
  EXPECT_GT(answers, 1000);
}

TEST(SafeMotionUnit, EvaluateIsAllocationFree) {
  Unit u;
  u.personAt(0.2, 0.4);
  EXPECT_EQ(u.smu->evaluate(u.req, u.res), Status::Ok);
  test::AllocationScope scope;
  int refused = 0;
  for (int k = 0; k < 100; ++k) refused += u.smu->evaluate(u.req, u.res) != Status::Ok;
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(refused, 0);
}

TEST(RobotFilePois, AreReadAndCheckedLikeTheRestOfTheFile) {
  const Model m = loadDefaultRobot();
  ASSERT_EQ(m.points_of_interest.size(), 8u);
  EXPECT_EQ(m.points_of_interest[0].name, "tool");
  std::string yaml = defaultRobotYaml();
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string t = yaml;
    t.replace(t.find(from), from.size(), to);
    try {
      loadRobotYaml(t, "robot.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(broken("frame: panda_link4, along", "frame: panda_link44, along").find("unknown link or frame 'panda_link44'"),
            std::string::npos);
  EXPECT_NE(broken("region: lower_leg}", "region: knee}").find("unknown body region 'knee'"), std::string::npos);
  EXPECT_NE(broken("{name: elbow, frame: panda_link4, along_motion: true", "{name: elbow, frame: panda_link4, direction: [0, 0, 0]")
                .find("must not be zero"),
            std::string::npos);
  EXPECT_NE(broken("primitive: sphere, size: 0.03", "primitive: blob, size: 0.03").find("'blob' is not one of"),
            std::string::npos);
}

TEST(SafetyScenarios, Thesis5_3_ThePoiStaysUnderItsCurveOnceThePersonIsClose) {
  const auto runs = test::runScenarioFile("scenarios/safety/thesis_5_3_base_oscillation.yaml");
  const auto& r = runs.begin()->second;
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  EXPECT_GT(r.metrics.time_within_threshold_s, 5.0);      // the person did come close
  EXPECT_LE(r.metrics.max_poi_command_ratio, 0.7 + 1e-3);  // the set point: at the margin, never above
  EXPECT_LE(r.metrics.max_poi_actual_ratio, 1.0);          // the robot: under the curve
  EXPECT_LT(r.metrics.min_time_rate, 0.5);                 // it did slow down ...
  const SimLog& log = r.sim->log();
  EXPECT_NEAR(log.at(log.rows() - 1, log.safety, 1), 1.0, 1e-9);  // ... and is back to full speed after they left
  // Smooth: the clock's rate never jumps by more than max_rate_change * dt outside the threshold.
  double worst_jump = 0;
  for (int k = 1; k < log.rows(); ++k) {
    const bool near = log.poiState(k, 0) == SimLog::PoiState::WithinThreshold || log.at(k - 1, log.poi, 6) > 1.5;
    if (!near) worst_jump = std::max(worst_jump, std::abs(log.at(k, log.safety, 1) - log.at(k - 1, log.safety, 1)));
  }
  EXPECT_LE(worst_jump, 2.0 * 1e-3 + 1e-12);
}

TEST(SafetyScenarios, WholeBodyEveryPoiStaysUnderItsCurveAndTheMotionCompletes) {
  const auto runs = test::runScenarioFile("scenarios/safety/whole_body_pois.yaml");
  const auto& r = runs.begin()->second;
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  EXPECT_GT(r.metrics.time_within_threshold_s, 5.0);
  EXPECT_LE(r.metrics.max_poi_command_ratio, 0.7 + 1e-3);
  EXPECT_LE(r.metrics.max_poi_actual_ratio, 1.0);
  EXPECT_TRUE(r.metrics.stable);
  EXPECT_LT(r.metrics.final_position_error_m, 1e-3);  // the same path, just slower
  EXPECT_LT(r.metrics.max_position_error_m, 0.01);
}

}  // namespace
}  // namespace omniwbc
