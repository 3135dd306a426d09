// Mass and COM from wheel loads: the thesis data set, loads from an
// independent forward model of the weighing (round wheels that roll on their
// supports, or contacts fixed in the chassis) inverted in any tilt direction,
// the Monte Carlo coverage, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

WheelLoadExperiment thesis() {
  return loadWheelLoadExperiment(test::sourcePath("examples/identification/thesis_wheel_loads.yaml"));
}

std::string thesisText() {
  std::ifstream in(test::sourcePath("examples/identification/thesis_wheel_loads.yaml"));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string replaced(std::string t, const std::string& from, const std::string& to) {
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

// The thesis' set-up written out as a planar moment balance about the line of
// the wheels left on the ground (2 and 3 at x = +0.215 m; 1 and 4 raised by
// 90.8 mm over 430 mm): W' (c_x - x_0) cos(alpha) + W' (c_z - z_0) sin(alpha)
// = sum_raised F_i (x_i - x_0) cos(alpha), with z_0 the height (in the chassis)
// of the points the reactions act on: c_z = z_0 + (m_x' - c_x) / tan(alpha).
double thesisPlanarCz(double cx, double z0) {
  const double alpha = std::asin(90.8 / 430.0);
  const double W2 = 42.15 + 67.0 + 64.5 + 29.6;
  const double mx2 = 0.215 * (-42.15 + 67.0 + 64.5 - 29.6) / W2;
  return z0 + (mx2 - cx) / std::tan(alpha);
}

TEST(ComIdentification, ReproducesTheThesisNumbers) {
  const ComResult r = identifyCom(thesis());
  EXPECT_NEAR(r.estimate.raw_mass, 206.25, 1e-9);                  // Table 5.1
  EXPECT_NEAR(r.estimate.mass, 201.65, 1e-9);                      // eq. 5.11
  EXPECT_NEAR(std::abs(r.estimate.raw_com.x()), 0.0153758, 5e-8);  // Table 5.1 magnitudes
  EXPECT_NEAR(std::abs(r.estimate.raw_com.y()), 0.0077170, 5e-8);
  EXPECT_FALSE(r.estimate.com_corrected);  // the bars' COMs are not in the thesis
  // Round wheels: the reactions act below the axles, 0.127 m above the contacts.
  EXPECT_NEAR(r.estimate.raw_com.z(), thesisPlanarCz(r.estimate.raw_com.x(), -0.345 + 0.127), 1e-9);
  EXPECT_GT(r.estimate.raw_com.z(), 0.0);  // thesis-notes: near +0.003 m from the centre
  EXPECT_LT(r.estimate.raw_com.z(), 0.01);
  // Worst case of the mass: 4 x (0.45 + 0.01) + 2 x 0.01 = 1.86 kg (eq. 5.1 with 0.01 kg).
  ASSERT_EQ(r.uncertainty[0].method, "worst_case");
  EXPECT_NEAR(r.uncertainty[0].value[0], 1.86, 1e-6);
  // c_x's worst case, written out: dc_x/dF_i = (x_i - c_x) / W, each mean load
  // within 0.46 kg; the thesis' 1.7842 % of |c_x| (eq. 5.4) is far smaller.
  double bound_cx = 0;
  for (double x : {-0.215, 0.215, 0.215, -0.215}) bound_cx += std::abs(x - r.estimate.raw_com.x()) * 0.46 / 206.25;
  EXPECT_NEAR(r.uncertainty[0].value[1], bound_cx, 1e-9);
  EXPECT_GT(r.uncertainty[0].value[1], 5 * 0.017842 * std::abs(r.estimate.raw_com.x()));
  // GUM and Monte Carlo agree on the standard deviations (a nearly linear model).
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(r.uncertainty[2].value[c], r.uncertainty[1].value[c], 0.05 * r.uncertainty[1].value[c]) << c;
}

// The same readings with the contacts held fixed in the chassis (the model of
// the earlier version): the lever arms at the contacts' height.
TEST(ComIdentification, FixedContactOptionOnTheThesisData) {
  const WheelLoadExperiment fixed = parseWheelLoadExperiment(
      replaced(thesisText(), "contact_model: round_wheel", "contact_model: fixed_contact"), "fixed.yaml");
  ASSERT_EQ(fixed.contact_model, WheelContactModel::FixedContact);
  const ComEstimate f = estimateCom(fixed), round = estimateCom(thesis());
  EXPECT_NEAR(f.raw_com.z(), thesisPlanarCz(f.raw_com.x(), -0.345), 1e-9);
  EXPECT_LT((f.raw_com.head<2>() - round.raw_com.head<2>()).norm(), 1e-12);  // level phase: the same points
  EXPECT_NEAR(f.raw_mass, round.raw_mass, 1e-12);
  // Without the key the model is the round wheel.
  const WheelLoadExperiment dflt =
      parseWheelLoadExperiment(replaced(thesisText(), "contact_model: round_wheel\n", ""), "default.yaml");
  EXPECT_EQ(dflt.contact_model, WheelContactModel::RoundWheel);
  EXPECT_NEAR(estimateCom(dflt).raw_com.z(), round.raw_com.z(), 1e-15);
}

// Each phase is normalised by its own total (the thesis' tilted loads sum to
// 203.25 kg, its level ones to 206.25 kg): a common factor on one phase's
// readings does not change the result.
TEST(ComIdentification, EachPhaseIsNormalisedByItsOwnTotal) {
  WheelLoadExperiment e = thesis();
  const ComEstimate before = estimateCom(e);
  double level = 0, tilted = 0;
  for (const auto& r : e.phases[0].readings) level += (r[0] + r[1]) / 2;
  for (const auto& r : e.phases[1].readings) tilted += (r[0] + r[1]) / 2;
  EXPECT_NEAR(level, 206.25, 1e-9);
  EXPECT_NEAR(tilted, 203.25, 1e-9);
  for (auto& r : e.phases[1].readings)
    for (double& v : r) v *= level / tilted;
  const ComEstimate after = estimateCom(e);
  EXPECT_LT((after.raw_com - before.raw_com).norm(), 1e-12);
  EXPECT_NEAR(after.raw_mass, before.raw_mass, 1e-12);
}

// The default robot's base uses the identified height of the COM: the shipped
// base parameters are what the identification supports.
TEST(ComIdentification, DefaultRobotUsesTheIdentifiedComHeight) {
  const Model m = loadDefaultRobot();
  const Inertia& base = m.body_inertia[Model::kChassisBody];  // chassis + wheels, as weighed
  EXPECT_NEAR(base.mass, identifyCom(thesis()).estimate.mass, 1e-9);
  EXPECT_NEAR(base.com.z(), identifyCom(thesis()).estimate.raw_com.z(), 1e-6);
}

// ---------------------------------------------------------------------------
// An independent forward model of the weighing, written without the
// identification's equations. A rigid chassis stands on four wheels in the
// world: the ground wheels on the floor (z = 0), the raised ones on horizontal
// supports at the elevation. Each wheel is either
//  - round: a circle of radius r about its axle centre, in the chassis' x-z
//    plane (axle along chassis y); it touches its support at the lowest point
//    of its rim, found numerically for the chassis' pose (so the contact rolls
//    round the rim as the chassis tilts); or
//  - a fixed contact: a point of the chassis (a foot).
// The pose (height, roll, pitch) is solved so that every wheel touches its
// support (Gauss-Newton on the four contact heights). The loads are vertical
// forces at the world contact points balancing the weight W at the COM:
// 6 equations (force and moment about the world origin) of which 3 are
// independent, for 4 unknowns. The case is statically indeterminate once; the
// loads are the minimum-norm solution of that linear system (what four equal
// vertical springs under a rigid chassis give: their forces are affine in the
// contacts' x and y, i.e. in the span of the equations' rows), plus a chosen
// multiple of its self-equilibrated null-space pattern (what a twisted chassis
// or unequal tyres add), which the identification must ignore.

struct Rig {
  std::vector<Vec3> centre;  ///< round: axle centres; fixed: contact points (chassis frame)
  double radius = 0.0;       ///< round wheels
  bool round = true;
};

/// Table 3.1's layout (wheels 1..4), axles `radius` above the contacts at z = -0.345 m.
Rig thesisRig(bool round, double radius = 0.127) {
  Rig rig;
  rig.round = round;
  rig.radius = radius;
  for (const auto& xy : {Eigen::Vector2d(-0.215, -0.2675), Eigen::Vector2d(0.215, -0.2675),
                         Eigen::Vector2d(0.215, 0.2675), Eigen::Vector2d(-0.215, 0.2675)})
    rig.centre.emplace_back(xy.x(), xy.y(), -0.345 + (round ? radius : 0.0));
  return rig;
}

struct Pose {
  Mat3 R = Mat3::Identity();  ///< chassis -> world
  Vec3 t = Vec3::Zero();
};

Pose poseOf(const Eigen::Vector3d& x) {  // x = (height, roll, pitch)
  Pose p;
  p.R = (Eigen::AngleAxisd(x[1], Vec3::UnitX()) * Eigen::AngleAxisd(x[2], Vec3::UnitY())).toRotationMatrix();
  p.t = Vec3(0, 0, x[0]);
  return p;
}

/// The world point where wheel w touches a horizontal support below it.
Vec3 contactInWorld(const Rig& rig, int w, const Pose& pose) {
  const Vec3 centre = pose.R * rig.centre[static_cast<std::size_t>(w)] + pose.t;
  if (!rig.round) return centre;
  // Rim point at angle phi: centre + r (cos(phi) X + sin(phi) Z), X, Z the chassis axes in the world.
  const Vec3 X = pose.R.col(0), Z = pose.R.col(2);
  auto height = [&](double phi) { return rig.radius * (std::cos(phi) * X.z() + std::sin(phi) * Z.z()); };
  double phi = 0, best = height(0);
  for (int k = 1; k < 720; ++k) {  // the lowest of 720 rim points, then Newton on d height / d phi = 0
    const double p = 2 * M_PI * k / 720;
    if (height(p) < best) best = height(p), phi = p;
  }
  for (int it = 0; it < 20; ++it) {
    const double d1 = rig.radius * (-std::sin(phi) * X.z() + std::cos(phi) * Z.z());
    const double d2 = rig.radius * (-std::cos(phi) * X.z() - std::sin(phi) * Z.z());
    phi -= d1 / d2;
  }
  return centre + rig.radius * (std::cos(phi) * X + std::sin(phi) * Z);
}

/// The chassis' pose with every wheel on its support (raised ones at `elevation`).
Pose place(const Rig& rig, const std::vector<int>& raised, double elevation) {
  auto residual = [&](const Eigen::Vector3d& x) {
    const Pose p = poseOf(x);
    Eigen::Vector4d r;
    for (int w = 0; w < 4; ++w) {
      const bool up = std::find(raised.begin(), raised.end(), w) != raised.end();
      r[w] = contactInWorld(rig, w, p).z() - (up ? elevation : 0.0);
    }
    return r;
  };
  Eigen::Vector3d x(0.345, 0, 0);
  for (int it = 0; it < 60; ++it) {
    Eigen::Matrix<double, 4, 3> J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[j] = 1e-6;
      J.col(j) = (residual(x + d) - residual(x - d)) / 2e-6;
    }
    const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-residual(x));
    x += step;
    if (step.norm() < 1e-15) break;
  }
  EXPECT_LT(residual(x).norm(), 1e-12) << "the wheels do not all reach their supports";
  return poseOf(x);
}

/// Loads (kg) of a chassis of mass W with its COM at c (chassis frame), standing as `pose`.
Eigen::Vector4d loads(const Rig& rig, const Pose& pose, double W, const Vec3& c, double twist) {
  const Vec3 g = pose.R * c + pose.t, ez = Vec3::UnitZ();
  Eigen::Matrix<double, 6, 4> A;
  Eigen::Matrix<double, 6, 1> b;
  for (int w = 0; w < 4; ++w) {
    const Vec3 q = contactInWorld(rig, w, pose);
    A.block<3, 1>(0, w) = ez;           // force F_w e_z
    A.block<3, 1>(3, w) = q.cross(ez);  // its moment about the world origin
  }
  b.head<3>() = W * ez;
  b.tail<3>() = g.cross(W * ez);
  const Eigen::Vector4d f = A.completeOrthogonalDecomposition().solve(b);
  EXPECT_LT((A * f - b).norm(), 1e-9 * W);  // the loads balance the weight
  const Eigen::MatrixXd null = A.fullPivLu().kernel();
  EXPECT_EQ(null.cols(), 1);
  return f + twist * W * null.col(0).normalized();
}

/// The experiment file's view of the rig: the contacts on a level floor and
/// the radius (what one would measure), no loads yet.
WheelLoadExperiment experimentOf(const Rig& rig, WheelContactModel model, double radius_in_file) {
  WheelLoadExperiment e;
  e.source = "synthetic";
  e.contact_model = model;
  for (int w = 0; w < 4; ++w) {
    e.wheel_names.push_back("w" + std::to_string(w + 1));
    e.contacts.push_back(rig.centre[static_cast<std::size_t>(w)] - (rig.round ? rig.radius : 0.0) * Vec3::UnitZ());
    e.radii.push_back(radius_in_file);
  }
  e.scale_resolution = 0.01;
  e.scale_deviation = 0.45;
  e.mc_samples = 1000;
  return e;
}

/// A phase weighed on the rig: level if `raised` is empty, else the raised
/// wheels at `elevation` and the span measured on the level contacts (the
/// distance from a raised contact to the line of the ground ones).
WheelLoadPhase weigh(const Rig& rig, const WheelLoadExperiment& e, const std::vector<int>& raised, double elevation,
                     double W, const Vec3& c, double twist) {
  WheelLoadPhase ph;
  ph.name = raised.empty() ? "level" : "tilted";
  const Eigen::Vector4d f = loads(rig, place(rig, raised, elevation), W, c, twist);
  for (int w = 0; w < 4; ++w) ph.readings.push_back({f[w]});
  if (!raised.empty()) {
    ph.raised = raised;
    std::vector<Eigen::Vector2d> ground;
    for (int w = 0; w < 4; ++w)
      if (std::find(raised.begin(), raised.end(), w) == raised.end()) ground.push_back(e.contacts[w].head<2>());
    const Eigen::Vector2d d = (ground[1] - ground[0]).normalized(),
                          r = e.contacts[static_cast<std::size_t>(raised[0])].head<2>() - ground[0];
    ph.span = std::abs(d.x() * r.y() - d.y() * r.x());
    ph.elevation = elevation;
    ph.tilt_angle = std::asin(elevation / ph.span);
  }
  return ph;
}

const std::vector<std::vector<int>> kRaisedPairs = {{0, 3}, {1, 2}, {0, 1}, {2, 3}};
bool pitchTilt(const std::vector<int>& raised) { return raised == std::vector<int>{0, 3} || raised == std::vector<int>{1, 2}; }

TEST(ComForwardModel, RoundWheelsTouchBelowTheirAxlesWhenPitched) {
  // A check of the forward model itself: pitched about y, each contact lies on
  // the vertical through its axle centre, r below it.
  const Rig rig = thesisRig(true);
  const Pose p = place(rig, {0, 3}, 0.0908);
  for (int w = 0; w < 4; ++w) {
    const Vec3 centre = p.R * rig.centre[static_cast<std::size_t>(w)] + p.t;
    EXPECT_LT((contactInWorld(rig, w, p) - (centre - rig.radius * Vec3::UnitZ())).norm(), 1e-12) << w;
  }
  EXPECT_NEAR(std::asin(-p.R(2, 0)), std::asin(0.0908 / 0.430), 1e-12);  // pitch: elevation over the axle span
}

// Tolerances: 1e-12 m and 1e-10 kg; the errors measured are about 2e-15 m and
// 1e-13 kg, and the wrong contact model misses c_z by a whole radius.
TEST(ComIdentification, RoundWheelModelRecoversTheComFromRolledWheels) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const double r = trial % 2 ? 0.127 : 0.08 + 0.06 * (u(rng) + 1);
    const Rig rig = thesisRig(true, r);
    const double W = 150 + 80 * (u(rng) + 1);
    const Vec3 c(0.05 * u(rng), 0.05 * u(rng), -0.05 + 0.15 * u(rng));
    const std::vector<int>& raised = kRaisedPairs[trial % kRaisedPairs.size()];
    const double elevation = 0.03 + 0.05 * (u(rng) + 1);
    WheelLoadExperiment e = experimentOf(rig, WheelContactModel::RoundWheel, r);
    e.phases.push_back(weigh(rig, e, {}, 0, W, c, 0.05 * u(rng)));
    e.phases.push_back(weigh(rig, e, raised, elevation, W, c, 0.05 * u(rng)));
    const ComEstimate est = estimateCom(e);
    EXPECT_NEAR(est.mass, W, 1e-10);
    EXPECT_LT((est.com - c).norm(), 1e-12) << "raised " << raised[0] << "," << raised[1] << " r " << r;
    // The fixed-contact model on the same loads: a pitch rolls the wheels and
    // the contacts are off by about a radius in z; a side tilt cambers the
    // wheels, whose (thin) rims then touch at the same point of the chassis.
    e.contact_model = WheelContactModel::FixedContact;
    const ComEstimate fixed = estimateCom(e);
    if (pitchTilt(raised))
      EXPECT_GT(std::abs(fixed.com.z() - c.z()), 0.5 * r);
    else
      EXPECT_LT((fixed.com - c).norm(), 1e-12);
  }
}

TEST(ComIdentification, FixedContactModelRecoversTheComFromFixedContacts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const Rig rig = thesisRig(false);
  for (int trial = 0; trial < 40; ++trial) {
    const double W = 150 + 80 * (u(rng) + 1);
    const Vec3 c(0.05 * u(rng), 0.05 * u(rng), -0.05 + 0.15 * u(rng));
    const std::vector<int>& raised = kRaisedPairs[trial % kRaisedPairs.size()];
    const double elevation = 0.03 + 0.05 * (u(rng) + 1);
    WheelLoadExperiment e = experimentOf(rig, WheelContactModel::FixedContact, 0.127);
    e.phases.push_back(weigh(rig, e, {}, 0, W, c, 0.05 * u(rng)));
    e.phases.push_back(weigh(rig, e, raised, elevation, W, c, 0.05 * u(rng)));
    const ComEstimate est = estimateCom(e);
    EXPECT_NEAR(est.mass, W, 1e-10);
    EXPECT_LT((est.com - c).norm(), 1e-12) << "raised " << raised[0] << "," << raised[1];
    // Read as round wheels of 0.127 m, the pitched loads give a COM a radius too high.
    e.contact_model = WheelContactModel::RoundWheel;
    if (pitchTilt(raised)) EXPECT_GT(std::abs(estimateCom(e).com.z() - c.z()), 0.5 * 0.127);
  }
}

TEST(ComIdentification, CombinesSeveralTiltedPhases) {
  const Rig rig = thesisRig(true);
  const double W = 190;
  const Vec3 c(0.012, -0.02, 0.01);
  WheelLoadExperiment e = experimentOf(rig, WheelContactModel::RoundWheel, rig.radius);
  e.phases.push_back(weigh(rig, e, {}, 0, W, c, 0.01));
  for (const auto& raised : kRaisedPairs) e.phases.push_back(weigh(rig, e, raised, 0.08, W, c, -0.02));
  const ComEstimate est = estimateCom(e);
  EXPECT_NEAR(est.mass, W, 1e-10);
  EXPECT_LT((est.com - c).norm(), 1e-12);
}

TEST(ComIdentification, SubtractsFixturesWithKnownCom) {
  const Rig rig = thesisRig(true);
  const double W = 200;
  const Vec3 c(0.02, -0.01, 0.004), bar_com(0.3, 0.0, 0.2);
  const double bar = 5.0;
  const Vec3 total_com = (W * c + bar * bar_com) / (W + bar);
  WheelLoadExperiment e = experimentOf(rig, WheelContactModel::RoundWheel, rig.radius);
  e.phases.push_back(weigh(rig, e, {}, 0, W + bar, total_com, 0.0));
  e.phases.push_back(weigh(rig, e, {0, 3}, 0.0908, W + bar, total_com, 0.0));
  e.subtract = {{"bar", bar, bar_com}};
  const ComEstimate est = estimateCom(e);
  EXPECT_TRUE(est.com_corrected);
  EXPECT_NEAR(est.mass, W, 1e-10);
  EXPECT_LT((est.com - c).norm(), 1e-12);
}

// With noise drawn from the documented reading model, the Monte Carlo 95 %
// interval covers the truth at about its stated rate.
TEST(ComIdentification, MonteCarloIntervalCoversTheTruthAtItsRate) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Rig rig = thesisRig(true);
  const double W = 200;
  const Vec3 c(0.015, -0.008, 0.003);
  const WheelLoadExperiment clean = [&] {
    WheelLoadExperiment e = experimentOf(rig, WheelContactModel::RoundWheel, rig.radius);
    e.phases.push_back(weigh(rig, e, {}, 0, W, c, 0.0));
    e.phases.push_back(weigh(rig, e, {0, 3}, 0.0908, W, c, 0.0));
    return e;
  }();
  const int trials = 200;
  Eigen::Vector4i covered = Eigen::Vector4i::Zero();
  for (int t = 0; t < trials; ++t) {
    WheelLoadExperiment e = clean;
    e.mc_seed = 1000 + t;
    for (auto& ph : e.phases)
      for (auto& r : ph.readings) {
        const double f = r[0];
        r.clear();
        for (int k = 0; k < 2; ++k) r.push_back(f + e.scale_resolution / 2 * u(rng) + e.scale_deviation * u(rng));
      }
    const ComResult res = identifyCom(e);
    const auto& mc = res.uncertainty[2];
    const Eigen::Vector4d truth(W, c.x(), c.y(), c.z());
    for (int k = 0; k < 4; ++k) covered[k] += truth[k] >= mc.low[k] && truth[k] <= mc.high[k];
  }
  for (int k = 0; k < 4; ++k) {
    const double rate = static_cast<double>(covered[k]) / trials;
    EXPECT_GT(rate, 0.90) << k;  // nominal 0.95; binomial sd over 200 trials is 0.015
    EXPECT_LT(rate, 0.995) << k;
  }
}

TEST(ComIdentificationErrors, RoundWheelsWithoutRadiiInTheApi) {
  WheelLoadExperiment e = thesis();
  e.radii.clear();
  try {
    (void)estimateCom(e);
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("thesis_wheel_loads.yaml: wheels"), std::string::npos) << what;
    EXPECT_NE(what.find("radius"), std::string::npos) << what;
  }
  e.contact_model = WheelContactModel::FixedContact;  // needs none
  EXPECT_NO_THROW((void)estimateCom(e));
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
TEST(ComIdentificationErrors, AbsurdLoad) {  // 1e8 kg gave a chassis of 1e8 kg with exit 0
  expectError("wheel_2: [51.4, 51.8]", "wheel_2: [51.4, 1e8]", {"phases[0].loads.wheel_2[1]", "over 100,000 kg"});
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
// Fixtures heavier than what the scales weighed gave a chassis of -2795 kg with exit 0 (issue 17).
TEST(ComIdentificationErrors, FixturesHeavierThanTheRobotAreRefused) {
  expectError("{name: bar_1, mass: 3.2}", "{name: bar_1, mass: 3000}",
              {"bad.yaml: subtract", "the fixtures weigh 3001.4 kg", "the chassis would weigh -"});
  // The shipped experiment, with its 4.6 kg of bars, is still identified.
  std::string t = thesisText();
  const WheelLoadExperiment e = parseWheelLoadExperiment(t, "ok.yaml");
  EXPECT_GT(estimateCom(e).mass, 0.0);
}
TEST(ComIdentificationErrors, UnknownRaisedWheel) {
  expectError("raised: [wheel_1, wheel_4]", "raised: [wheel_1, wheel_9]", {"phases[1].tilt.raised[1]", "unknown wheel"});
}
TEST(ComIdentificationErrors, RoundWheelWithoutRadius) {
  expectError("contact: [0.215, -0.2675, -0.345], radius: 0.127", "contact: [0.215, -0.2675, -0.345]",
              {"bad.yaml", "wheels[1].radius", "is missing", "fixed_contact"});
}
TEST(ComIdentificationErrors, NegativeRadius) {
  expectError("contact: [0.215, 0.2675, -0.345], radius: 0.127", "contact: [0.215, 0.2675, -0.345], radius: -0.1",
              {"bad.yaml", "wheels[2].radius", ">= 0"});
}
TEST(ComIdentificationErrors, VerticalAxle) {
  expectError("radius: 0.127}", "radius: 0.127, axle: [0, 0, 1]}", {"bad.yaml", "wheels[0].axle", "vertical"});
}
TEST(ComIdentificationErrors, UnknownContactModel) {
  expectError("contact_model: round_wheel", "contact_model: round", {"bad.yaml", "contact_model", "round_wheel, fixed_contact"});
}

}  // namespace
}  // namespace omniwbc
