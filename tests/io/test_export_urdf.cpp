// Direct tests of exportUrdf: the text is well-formed, and reading it back with
// loadRobotUrdf gives the same robot (structure, inertias, axes, limits, frames,
// and the same forward kinematics and mass matrix at random configurations).
//
// What the exporter writes for values a URDF cannot hold (robot_export.hpp):
//  * a position limit that is infinite is written as -1e9 / +1e9, except a
//    revolute joint unlimited on both sides, which becomes type="continuous"
//    (the reader then gives +-inf again; a prismatic or a one-sided revolute
//    joint comes back with the finite +-1e9);
//  * an infinite velocity or effort limit is written as 0, which the reader
//    takes as "unlimited" (+inf);
//  * qdd_max and taud_max are not written (URDF has no field): they come back +inf;
//  * gravity, the mecanum wheels and the points of interest are not written (the
//    wheels' inertias are already lumped into the chassis body, so the dynamics
//    are kept); every named frame becomes a massless link on a fixed joint.
//
// And what ROS needs of it (robot_state_publisher, rviz), read with urdfdom as
// they read it: with floating_base the robot is rooted at the chassis link and
// every link sits where the model's forward kinematics puts it relative to the
// chassis; every body the physics model (MJCF) draws has those shapes as visuals.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/model/arm_only.hpp"
#include "omniwbc/model/model_builder.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// A small XML checker: enough to see that tags nest and close, attributes are
// quoted, and to collect the elements with their attributes.

struct Element {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::string parent_tag;
};

struct XmlCheck {
  bool ok = true;
  std::string error;
  std::string root;
  int roots = 0;
  std::vector<Element> elements;
};

XmlCheck checkXml(const std::string& s) {
  XmlCheck r;
  auto fail = [&](const std::string& e, std::size_t at) {
    if (r.ok) r.error = e + " at offset " + std::to_string(at);
    r.ok = false;
  };
  std::vector<std::string> stack;
  std::size_t i = 0;
  if (s.rfind("<?xml", 0) != 0) fail("no XML declaration at the start", 0);
  auto isName = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' || c == '.'; };
  while (i < s.size() && r.ok) {
    if (s[i] != '<') {
      // Character data: only whitespace is expected in a URDF written by us, and never '&' or '>'.
      if (!std::isspace(static_cast<unsigned char>(s[i]))) fail(std::string("text outside tags: '") + s[i] + "'", i);
      ++i;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0) {
      const std::size_t e = s.find("?>", i);
      if (e == std::string::npos) fail("unterminated <?", i);
      if (!stack.empty() || r.roots > 0) fail("processing instruction after the root", i);
      i = e + 2;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t e = s.find("-->", i);
      if (e == std::string::npos) fail("unterminated comment", i);
      i = e + 3;
      continue;
    }
    const bool closing = i + 1 < s.size() && s[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    std::string name;
    while (j < s.size() && isName(s[j])) name += s[j++];
    if (name.empty()) {
      fail("empty tag name", i);
      break;
    }
    if (closing) {
      if (j >= s.size() || s[j] != '>') fail("junk in closing tag", j);
      if (stack.empty() || stack.back() != name) fail("closing </" + name + "> does not match", i);
      if (!stack.empty()) stack.pop_back();
      i = j + 1;
      continue;
    }
    Element el;
    el.tag = name;
    el.parent_tag = stack.empty() ? "" : stack.back();
    bool self_closing = false;
    while (r.ok) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) {
        fail("unterminated tag <" + name, i);
        break;
      }
      if (s[j] == '>') {
        ++j;
        break;
      }
      if (s.compare(j, 2, "/>") == 0) {
        self_closing = true;
        j += 2;
        break;
      }
      std::string an;
      while (j < s.size() && isName(s[j])) an += s[j++];
      if (an.empty() || j + 1 >= s.size() || s[j] != '=' || s[j + 1] != '"') {
        fail("malformed attribute in <" + name + ">", j);
        break;
      }
      j += 2;
      const std::size_t e = s.find('"', j);
      if (e == std::string::npos) {
        fail("unterminated attribute value", j);
        break;
      }
      const std::string val = s.substr(j, e - j);
      if (val.find('<') != std::string::npos) fail("'<' in an attribute value", j);
      // '&' only as the start of an entity.
      for (std::size_t k = val.find('&'); k != std::string::npos; k = val.find('&', k + 1))
        if (val.find(';', k) == std::string::npos) fail("bare '&' in an attribute value", j + k);
      if (el.attr.count(an)) fail("duplicate attribute " + an, j);
      el.attr[an] = val;
      j = e + 1;
    }
    if (stack.empty()) {
      ++r.roots;
      r.root = name;
    }
    r.elements.push_back(el);
    if (!self_closing) stack.push_back(name);
    i = j;
  }
  if (r.ok && !stack.empty()) fail("unclosed <" + stack.back() + ">", s.size());
  if (r.ok && r.roots != 1) fail("expected one root element, got " + std::to_string(r.roots), 0);
  return r;
}

bool parsesAsFiniteNumbers(const std::string& text, int count) {
  std::istringstream in(text);
  for (int k = 0; k < count; ++k) {
    std::string tok;
    if (!(in >> tok)) return false;
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size() || !std::isfinite(v)) return false;
  }
  std::string rest;
  return !(in >> rest);
}

// ---------------------------------------------------------------------------
// Comparing a model with its round trip.

/// Index in b of every body of a (by name); -1 if missing.
std::vector<int> bodyMap(const Model& a, const Model& b) {
  std::vector<int> map(a.nv);
  for (int i = 0; i < a.nv; ++i) map[i] = b.bodyId(a.body_names[i]);
  return map;
}

Eigen::VectorXd permuted(const Eigen::VectorXd& x, const std::vector<int>& map) {
  Eigen::VectorXd y(x.size());
  for (int i = 0; i < static_cast<int>(map.size()); ++i) y[map[i]] = x[i];
  return y;
}

double rotationDistance(const Mat3& A, const Mat3& B) { return (A - B).cwiseAbs().maxCoeff(); }

/// The expected limit after the round trip, by the rules in the header comment.
double expectedPositionLimit(double v, bool continuous, double unlimited) {
  if (std::isfinite(v)) return v;
  return continuous ? v : unlimited;
}

void expectSameRobot(const Model& a, const Model& b, const std::string& label) {
  ASSERT_EQ(a.nv, b.nv) << label;
  ASSERT_EQ(a.n_base, b.n_base) << label;
  EXPECT_EQ(a.name, b.name) << label;
  EXPECT_NEAR(a.base_height, b.base_height, 1e-15) << label;
  const std::vector<int> map = bodyMap(a, b);
  for (int i = 0; i < a.nv; ++i) {
    const std::string w = label + " body " + a.body_names[i];
    ASSERT_GE(map[i], 0) << w << " missing";
    const int j = map[i];
    if (i < Model::kBaseDofs) EXPECT_EQ(j, i) << w << ": the base joints keep their place";
    EXPECT_EQ(a.joint_names[i], b.joint_names[j]) << w;
    EXPECT_EQ(a.joint_type[i], b.joint_type[j]) << w;
    EXPECT_EQ(a.parent[i] < 0 ? std::string("world") : a.body_names[a.parent[i]],
              b.parent[j] < 0 ? std::string("world") : b.body_names[b.parent[j]])
        << w;
    EXPECT_LT((a.joint_axis[i] - b.joint_axis[j]).norm(), 1e-15) << w;
    EXPECT_LT((a.joint_placement[i].p - b.joint_placement[j].p).norm(), 1e-15) << w;
    EXPECT_LT(rotationDistance(a.joint_placement[i].R, b.joint_placement[j].R), 1e-14) << w;

    // Inertia: mass, COM in the body frame and inertia about the COM in the body's
    // axes; and, the same thing differently expressed, the inertia about the body origin.
    const Inertia &ia = a.body_inertia[i], &ib = b.body_inertia[j];
    EXPECT_EQ(ia.mass, ib.mass) << w;
    if (ia.mass > 0) {
      EXPECT_LT((ia.com - ib.com).norm(), 1e-15) << w;
      EXPECT_LT((ia.I_com - ib.I_com).cwiseAbs().maxCoeff(), 1e-14 * (1 + ia.I_com.norm())) << w;
      EXPECT_LT((ia.aboutOrigin() - ib.aboutOrigin()).cwiseAbs().maxCoeff(), 1e-12 * (1 + ia.aboutOrigin().norm()))
          << w;
    } else {
      EXPECT_TRUE(ia.I_com.isZero(0.0)) << w << ": a massless body with an inertia would lose it";
    }

    // Limits.
    const JointLimits &la = a.limits[i], &lb = b.limits[j];
    const bool continuous =
        a.joint_type[i] == JointType::Revolute && !std::isfinite(la.q_min) && !std::isfinite(la.q_max);
    EXPECT_EQ(lb.q_min, expectedPositionLimit(la.q_min, continuous, -1e9)) << w;
    EXPECT_EQ(lb.q_max, expectedPositionLimit(la.q_max, continuous, 1e9)) << w;
    EXPECT_EQ(lb.qd_max, la.qd_max > 0 ? la.qd_max : kInf) << w;
    EXPECT_EQ(lb.tau_max, la.tau_max > 0 ? la.tau_max : kInf) << w;
    EXPECT_EQ(lb.qdd_max, kInf) << w;
    EXPECT_EQ(lb.taud_max, kInf) << w;
  }

  // Frames: every named frame survives, on the same body, at the same placement.
  // The reader adds one frame per link, so b may also hold the bodies' own frames.
  std::set<std::string> names;
  for (const Frame& f : a.frames) {
    names.insert(f.name);
    const int k = b.frameId(f.name);
    ASSERT_GE(k, 0) << label << " frame " << f.name << " missing";
    const Frame& g = b.frames[k];
    EXPECT_EQ(a.body_names[f.body], b.body_names[g.body]) << label << " frame " << f.name;
    EXPECT_LT((f.placement.p - g.placement.p).norm(), 1e-15) << label << " frame " << f.name;
    EXPECT_LT(rotationDistance(f.placement.R, g.placement.R), 1e-14) << label << " frame " << f.name;
  }
  for (const Frame& g : b.frames)
    if (!names.count(g.name)) {
      EXPECT_EQ(g.name, b.body_names[g.body]) << label << ": extra frame " << g.name << " is not a body's own";
      EXPECT_TRUE(g.placement.R.isIdentity(0.0) && g.placement.p.isZero(0.0)) << label << " frame " << g.name;
    }
  ASSERT_GE(b.vehicle_frame, 0);
  EXPECT_EQ(a.frames[a.vehicle_frame].name, b.frames[b.vehicle_frame].name) << label << ": V";
}

/// The property a user cares about: identical kinematics and dynamics.
void expectSameKinematicsAndDynamics(const Model& a, const Model& b, const std::string& label, unsigned seed) {
  ASSERT_EQ(a.nv, b.nv);
  const std::vector<int> map = bodyMap(a, b);
  Data da(a), db(b);
  std::mt19937 rng(seed);
  for (int s = 0; s < 25; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(a, rng), qd = test::randomVelocity(a, rng, 1.0);
    const Eigen::VectorXd qb = permuted(q, map), qdb = permuted(qd, map);
    ASSERT_EQ(forwardKinematics(a, da, q), Status::Ok);
    ASSERT_EQ(forwardKinematics(b, db, qb), Status::Ok);
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
      const int g = b.frameId(a.frames[f].name);
      ASSERT_GE(g, 0);
      EXPECT_LT((da.oMf[f].p - db.oMf[g].p).norm(), 1e-9) << label << " frame " << a.frames[f].name;
      EXPECT_LT(rotationDistance(da.oMf[f].R, db.oMf[g].R), 1e-9) << label << " frame " << a.frames[f].name;
    }
    ASSERT_EQ(crba(a, da, q), Status::Ok);
    ASSERT_EQ(crba(b, db, qb), Status::Ok);
    double err = 0;
    for (int i = 0; i < a.nv; ++i)
      for (int j = 0; j < a.nv; ++j) err = std::max(err, std::abs(da.M(i, j) - db.M(map[i], map[j])));
    EXPECT_LT(err, 1e-9) << label << " mass matrix, sample " << s;
    // Gravity is not written: with the same (default) gravity the bias forces agree too.
    if ((a.gravity - b.gravity).norm() == 0) {
      ASSERT_EQ(nonLinearEffects(a, da, q, qd), Status::Ok);
      ASSERT_EQ(nonLinearEffects(b, db, qb, qdb), Status::Ok);
      EXPECT_LT((permuted(da.bias, map) - db.bias).norm(), 1e-9 * (1 + da.bias.norm())) << label << " bias";
    }
  }
}

Model roundTrip(const Model& m) { return loadRobotUrdf(exportUrdf(m), m.name + " (exported)"); }

// ---------------------------------------------------------------------------

TEST(ExportUrdf, TextIsWellFormedXmlDescribingATree) {
  for (const auto& [label, m] : test::allTestRobots()) {
    const std::string text = exportUrdf(m);
    const XmlCheck x = checkXml(text);
    ASSERT_TRUE(x.ok) << label << ": " << x.error;
    EXPECT_EQ(x.root, "robot") << label;
    std::set<std::string> links, joints, children;
    std::vector<std::pair<std::string, std::string>> edges;  // parent, child
    int robot_named = 0;
    for (const Element& e : x.elements) {
      if (e.tag == "robot") robot_named += e.attr.count("name") && e.attr.at("name") == m.name;
      if (e.tag == "link") {
        ASSERT_TRUE(e.attr.count("name")) << label;
        EXPECT_EQ(e.parent_tag, "robot") << label;
        EXPECT_TRUE(links.insert(e.attr.at("name")).second) << label << ": duplicate link " << e.attr.at("name");
      }
      if (e.tag == "joint" && e.parent_tag == "robot") {
        ASSERT_TRUE(e.attr.count("name") && e.attr.count("type")) << label;
        EXPECT_TRUE(joints.insert(e.attr.at("name")).second) << label << ": duplicate joint " << e.attr.at("name");
        const std::string& t = e.attr.at("type");
        EXPECT_TRUE(t == "revolute" || t == "continuous" || t == "prismatic" || t == "fixed") << label << " " << t;
      }
      if (e.tag == "parent" || e.tag == "child") {
        EXPECT_EQ(e.parent_tag, "joint") << label;
        ASSERT_TRUE(e.attr.count("link")) << label;
        if (e.tag == "parent") edges.push_back({e.attr.at("link"), ""});
        else {
          ASSERT_FALSE(edges.empty());
          edges.back().second = e.attr.at("link");
        }
      }
      // Every number is finite (no "inf" or "nan" reaches the file).
      for (const char* key : {"xyz", "rpy"})
        if (e.attr.count(key)) EXPECT_TRUE(parsesAsFiniteNumbers(e.attr.at(key), 3)) << label << " " << key << "=" << e.attr.at(key);
      for (const char* key : {"value", "ixx", "ixy", "ixz", "iyy", "iyz", "izz", "lower", "upper", "effort", "velocity"})
        if (e.attr.count(key)) EXPECT_TRUE(parsesAsFiniteNumbers(e.attr.at(key), 1)) << label << " " << key << "=" << e.attr.at(key);
      if (e.tag == "limit") {
        EXPECT_LE(std::stod(e.attr.at("lower")), std::stod(e.attr.at("upper"))) << label;
        EXPECT_GE(std::stod(e.attr.at("effort")), 0.0) << label;
        EXPECT_GE(std::stod(e.attr.at("velocity")), 0.0) << label;
      }
    }
    EXPECT_EQ(robot_named, 1) << label;
    // A tree rooted at "world": every link but the root is the child of exactly one joint.
    EXPECT_EQ(edges.size(), joints.size()) << label;
    for (const auto& [p, c] : edges) {
      EXPECT_TRUE(links.count(p)) << label << ": unknown parent link " << p;
      EXPECT_TRUE(links.count(c)) << label << ": unknown child link " << c;
      EXPECT_TRUE(children.insert(c).second) << label << ": link " << c << " has two parents";
    }
    EXPECT_EQ(children.size() + 1, links.size()) << label;
    EXPECT_TRUE(links.count("world") && !children.count("world")) << label;
    // One movable joint per body, one fixed joint per frame not named like its body.
    int movable = 0;
    for (const Element& e : x.elements)
      if (e.tag == "joint" && e.parent_tag == "robot" && e.attr.at("type") != "fixed") ++movable;
    EXPECT_EQ(movable, m.nv) << label;
  }
}

TEST(ExportUrdf, RoundTripGivesTheSameStructureInertiasLimitsAndFrames) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Model r;
    ASSERT_NO_THROW(r = roundTrip(m)) << label;
    expectSameRobot(m, r, label);
    // The dynamics do not need the wheels' list: their inertia stays lumped in the chassis.
    double ma = 0, mb = 0;
    for (const auto& in : m.body_inertia) ma += in.mass;
    for (const auto& in : r.body_inertia) mb += in.mass;
    EXPECT_NEAR(ma, mb, 1e-12 * ma) << label;
  }
}

TEST(ExportUrdf, RoundTripGivesTheSameForwardKinematicsAndMassMatrix) {
  unsigned seed = 50;
  for (const auto& [label, m] : test::allTestRobots()) {
    Model r;
    ASSERT_NO_THROW(r = roundTrip(m)) << label;
    expectSameKinematicsAndDynamics(m, r, label, seed++);
  }
}

TEST(ExportUrdf, ASecondRoundTripChangesNothing) {
  // Exporting the reloaded robot and reading it again: the reader's extra frames
  // (one per link) are skipped by the writer and re-created, nothing drifts.
  for (const auto& [label, m] : test::allTestRobots()) {
    const Model r = roundTrip(m);
    const Model r2 = roundTrip(r);
    expectSameRobot(r, r2, label + " (second trip)");
    EXPECT_EQ(r.frames.size(), r2.frames.size()) << label;
  }
}

TEST(ExportUrdf, RoundTripKeepsTheSpecialFrames) {
  // V, A and E of the reloaded robot. The reader takes A as the parent link of the
  // first arm joint and E as the deepest link.
  for (const auto& [label, m] : test::allTestRobots()) {
    const Model r = roundTrip(m);
    EXPECT_EQ(m.frames[m.vehicle_frame].name, r.frames[r.vehicle_frame].name) << label << ": V";
    ASSERT_GE(m.tool_frame, 0);
    ASSERT_GE(r.tool_frame, 0);
    EXPECT_EQ(m.frames[m.tool_frame].name, r.frames[r.tool_frame].name) << label << ": E";
  }
}

TEST(ExportUrdf, RoundTripKeepsTheArmBaseFrame) {
  for (const auto& [label, m] : test::allTestRobots()) {
    const Model r = roundTrip(m);
    ASSERT_GE(m.arm_base_frame, 0) << label;
    ASSERT_GE(r.arm_base_frame, 0) << label;
    EXPECT_EQ(m.frames[m.arm_base_frame].name, r.frames[r.arm_base_frame].name) << label << ": A";
  }
}

// A robot built in code with what a URDF cannot hold directly: unlimited joints
// of every kind, one-sided limits, general rotations, and frames at pitch +-90 deg
// (the singularity of roll-pitch-yaw).
Model unusualRobot(const Mat3& frame_rotation) {
  ModelBuilder b("unusual", "unusual (built in code)");
  b.addPlanarBase(0.3, "chassis");
  b.addInertia(Model::kChassisBody, {50.0, Vec3(0.01, -0.02, 0.1), Vec3(2, 3, 4).asDiagonal()});
  const Mat3 R1 = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.1).normalized().toRotationMatrix();
  JointLimits unlimited;  // every field infinite
  const int l1 = b.addJoint("j_continuous", "l1", Model::kChassisBody, SE3(R1, Vec3(0.1, 0.0, 0.2)),
                            JointType::Revolute, Vec3(0.2, -0.3, 0.9), unlimited);
  Mat3 I1;
  I1 << 0.05, 0.001, -0.002, 0.001, 0.04, 0.003, -0.002, 0.003, 0.03;
  b.addInertia(l1, {2.0, Vec3(0.0, 0.05, 0.1), I1});
  JointLimits one_sided;
  one_sided.q_min = -1.25;
  one_sided.qd_max = 2.5;
  one_sided.tau_max = 30.0;
  one_sided.qdd_max = 10.0;  // not representable: comes back +inf
  const int l2 = b.addJoint("j_one_sided", "l2", l1, SE3(rotY(M_PI / 2), Vec3(0, 0, 0.3)), JointType::Revolute,
                            Vec3::UnitX(), one_sided);
  b.addInertia(l2, {1.5, Vec3(0.1, 0, 0), Vec3(0.002, 0.01, 0.01).asDiagonal()});
  const int l3 = b.addJoint("j_prismatic", "l3", l2, SE3(rotX(-M_PI / 2) * rotZ(0.4), Vec3(0.25, 0, 0)),
                            JointType::Prismatic, Vec3(1, 1, 0), unlimited);
  b.addInertia(l3, {0.8, Vec3(0, 0, 0.02), Vec3(0.001, 0.001, 0.0005).asDiagonal()});
  b.addFrame("gimbal", l3, SE3(frame_rotation, Vec3(0.01, 0.02, 0.03)));
  b.addFrame("tool", l3, SE3(R1.transpose(), Vec3(0, 0, 0.1)));
  b.setSpecialFrames("", "tool", "tool");
  return b.build();
}

TEST(ExportUrdf, UnlimitedValuesAreWrittenAsDocumentedAndReadBack) {
  const Model m = unusualRobot(rotZ(0.3) * rotY(0.2) * rotX(-0.4));
  const std::string text = exportUrdf(m);
  ASSERT_TRUE(checkXml(text).ok) << checkXml(text).error;
  auto jointLine = [&](const std::string& name) {
    const std::size_t k = text.find("<joint name=\"" + name + "\"");
    EXPECT_NE(k, std::string::npos) << name;
    return k == std::string::npos ? std::string() : text.substr(k, text.find('\n', k) - k);
  };
  const std::string jc = jointLine("j_continuous"), jo = jointLine("j_one_sided"), jp = jointLine("j_prismatic");
  EXPECT_NE(jc.find("type=\"continuous\""), std::string::npos) << jc;
  EXPECT_NE(jc.find("effort=\"0\" velocity=\"0\""), std::string::npos) << jc;
  EXPECT_NE(jo.find("type=\"revolute\""), std::string::npos) << jo;
  EXPECT_NE(jo.find("lower=\"-1.25\" upper=\"1000000000\""), std::string::npos) << jo;
  EXPECT_NE(jo.find("effort=\"30\" velocity=\"2.5\""), std::string::npos) << jo;
  EXPECT_NE(jp.find("type=\"prismatic\""), std::string::npos) << jp;
  EXPECT_NE(jp.find("lower=\"-1000000000\" upper=\"1000000000\""), std::string::npos) << jp;
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);

  const Model r = roundTrip(m);
  const JointLimits &c = r.limits[r.bodyId("l1")], &o = r.limits[r.bodyId("l2")], &p = r.limits[r.bodyId("l3")];
  EXPECT_EQ(c.q_min, -kInf);
  EXPECT_EQ(c.q_max, kInf);
  EXPECT_EQ(c.qd_max, kInf);
  EXPECT_EQ(c.tau_max, kInf);
  EXPECT_EQ(o.q_min, -1.25);
  EXPECT_EQ(o.q_max, 1e9);
  EXPECT_EQ(o.qd_max, 2.5);
  EXPECT_EQ(o.tau_max, 30.0);
  EXPECT_EQ(o.qdd_max, kInf);
  EXPECT_EQ(p.q_min, -1e9);
  EXPECT_EQ(p.q_max, 1e9);
  // The planar base's unlimited x and y come back as +-1e9, the yaw as continuous.
  EXPECT_EQ(r.limits[0].q_min, -1e9);
  EXPECT_EQ(r.limits[1].q_max, 1e9);
  EXPECT_EQ(r.limits[2].q_min, -kInf);
  EXPECT_EQ(r.limits[2].q_max, kInf);
  expectSameRobot(m, r, "unusual");
  expectSameKinematicsAndDynamics(m, r, "unusual", 60);
}

/// A rotation at pitch +-90 deg through a quaternion product, as the URDF reader
/// builds every origin (rpy -> quaternion -> matrix): the entries that are 0 in
/// exact arithmetic carry independent rounding noise.
Mat3 viaQuaternion(double yaw, double pitch, double roll) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                               Eigen::AngleAxisd(roll, Vec3::UnitX());
  return q.normalized().toRotationMatrix();
}

TEST(ExportUrdf, RotationsAtPitchNinetyDegreesFromRotationMatricesSurvive) {
  // rotationToRpy is singular at pitch = +-90 deg: roll and yaw are then only
  // determined together. Rotations there (and next to it) composed of elementary
  // rotation matrices must come back as the same rotation.
  const std::vector<std::pair<std::string, Mat3>> cases = {
      {"Ry(pi/2)", rotY(M_PI / 2)},
      {"Ry(-pi/2)", rotY(-M_PI / 2)},
      {"Rz(0.3) Ry(pi/2) Rx(0.2)", rotZ(0.3) * rotY(M_PI / 2) * rotX(0.2)},
      {"Rz(-1.1) Ry(-pi/2) Rx(0.7)", rotZ(-1.1) * rotY(-M_PI / 2) * rotX(0.7)},
      {"Ry(pi/2 - 1e-7) Rx(0.4)", rotY(M_PI / 2 - 1e-7) * rotX(0.4)},
  };
  for (const auto& [what, R] : cases) {
    const Model m = unusualRobot(R);
    const Model r = roundTrip(m);
    const Frame& g = r.frames[r.frameId("gimbal")];
    EXPECT_LT(rotationDistance(g.placement.R, R), 1e-12) << what;
    // The joint placement rotY(pi/2) of j_one_sided is in every case.
    expectSameKinematicsAndDynamics(m, r, "gimbal " + what, 61);
  }
}

TEST(ExportUrdf, RotationsAtPitchNinetyDegreesFromQuaternionsSurvive) {
  for (const auto& [yaw, roll] : std::vector<std::pair<double, double>>{{0.3, 0.2}, {-1.1, 0.7}, {1.0, 0.0}, {2.0, 1.0}})
    for (const double pitch : {M_PI / 2, -M_PI / 2}) {
      const Mat3 R = viaQuaternion(yaw, pitch, roll);
      const Model m = unusualRobot(R);
      const Model r = roundTrip(m);
      EXPECT_LT(rotationDistance(r.frames[r.frameId("gimbal")].placement.R, R), 1e-12)
          << "yaw " << yaw << " pitch " << pitch << " roll " << roll;
      expectSameKinematicsAndDynamics(m, r, "gimbal quaternion", 62);
    }
  // The same from a URDF file: a sensor mounted with pitch = 90 deg.
  const std::string urdf = R"(<?xml version="1.0"?><robot name="pitched">
  <link name="world"/><link name="a"/><link name="b"/>
  <link name="c"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="20"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="d"><inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="sensor"/>
  <joint name="jx" type="prismatic"><parent link="world"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="100" velocity="1"/></joint>
  <joint name="jy" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="100" velocity="1"/></joint>
  <joint name="jz" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/></joint>
  <joint name="j1" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0 0.3" rpy="0.3 1.5707963267948966 -0.4"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="sensor_fixed" type="fixed"><parent link="d"/><child link="sensor"/>
    <origin xyz="0.1 0 0" rpy="1.1 -1.5707963267948966 0.2"/></joint>
</robot>)";
  const Model m = loadRobotUrdf(urdf, "pitched.urdf");
  const Model r = roundTrip(m);
  expectSameRobot(m, r, "pitched.urdf");
  expectSameKinematicsAndDynamics(m, r, "pitched.urdf", 63);
}

/// A planar base and one revolute link whose names use characters XML reserves
/// ('&', '<', '"'); returns the builder and sets `link` to the link's body.
ModelBuilder specialNamesRobot(const std::string& chassis, int& link) {
  ModelBuilder b("R&D \"arm\"", "built in code");
  b.addPlanarBase(0.3, chassis);
  b.addInertia(Model::kChassisBody, {50.0, Vec3::Zero(), Vec3(2, 3, 4).asDiagonal()});
  JointLimits l;
  l.q_min = -1;
  l.q_max = 1;
  link = b.addJoint("joint<1>", "link&1", Model::kChassisBody, SE3(Mat3::Identity(), Vec3(0, 0, 0.2)),
                           JointType::Revolute, Vec3::UnitZ(), l);
  b.addInertia(link, {1.0, Vec3(0, 0, 0.1), Vec3(0.01, 0.01, 0.01).asDiagonal()});
  return b;
}

TEST(ExportUrdf, NamesWithXmlSpecialCharactersSurvive) {
  // A robot name or link name may contain characters XML reserves ('&', '<', '"').
  int a = -1;
  ModelBuilder b = specialNamesRobot("chassis", a);
  const Model m = b.build();
  const std::string text = exportUrdf(m);
  const XmlCheck x = checkXml(text);
  ASSERT_TRUE(x.ok) << x.error;
  Model r;
  ASSERT_NO_THROW(r = roundTrip(m));
  EXPECT_EQ(r.name, m.name);
  EXPECT_GE(r.bodyId("link&1"), 0);
  expectSameRobot(m, r, "special names");
}

// Control characters cannot be written into XML 1.0 (most are forbidden, the rest fold into spaces): a
// robot whose link, joint or robot name has one is refused when it is built, naming the code; in YAML.
TEST(ExportUrdf, NamesWithControlCharactersAreRefusedWhenTheRobotIsBuilt) {
  for (const char* bad : {"tab\there", "line\nfeed", "bell\x07"}) {
    int a = -1;
    EXPECT_THROW(specialNamesRobot(bad, a).build(), Error) << bad;
    ModelBuilder b("robot\x01", "built in code");
    b.addPlanarBase(0.3, "chassis");
    try {
      b.build();
      ADD_FAILURE() << "a robot name with a control character was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("robot name: contains a control character (code 1)"), std::string::npos)
          << e.what();
    }
  }
  std::string yaml = test::readFile(test::sourcePath("robots/rbkairos_panda.yaml"));
  const std::string name = "name: rbkairos_panda";
  ASSERT_NE(yaml.find(name), std::string::npos);
  yaml.replace(yaml.find(name), name.size(), "name: \"rbkairos\\tpanda\"");
  try {
    loadRobotYaml(yaml, "bad.yaml");
    ADD_FAILURE() << "a YAML robot name with a tab was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("control character (code 9)"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// The URDF as ROS reads it (urdfdom).

urdf::ModelInterfaceSharedPtr parsed(const std::string& text) { return urdf::parseURDF(text); }

SE3 fromUrdf(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return SE3(q.normalized().toRotationMatrix(), Vec3(p.position.x, p.position.y, p.position.z));
}

/// Every link's pose in the root link at q (by joint name), as robot_state_publisher computes it.
std::map<std::string, SE3> linkPoses(const urdf::ModelInterface& u, const Model& m, const Eigen::VectorXd& q) {
  std::map<std::string, SE3> X;
  std::vector<urdf::LinkConstSharedPtr> todo{u.getRoot()};
  X[u.getRoot()->name] = SE3::Identity();
  while (!todo.empty()) {
    const urdf::LinkConstSharedPtr l = todo.back();
    todo.pop_back();
    for (const urdf::LinkSharedPtr& c : l->child_links) {
      const urdf::JointConstSharedPtr& j = c->parent_joint;
      SE3 motion = SE3::Identity();
      if (j->type != urdf::Joint::FIXED) {
        const Vec3 axis(j->axis.x, j->axis.y, j->axis.z);
        const auto it = std::find(m.joint_names.begin(), m.joint_names.end(), j->name);
        EXPECT_NE(it, m.joint_names.end()) << "joint " << j->name << " is not the model's";
        const double qi = it == m.joint_names.end() ? 0.0 : q[it - m.joint_names.begin()];
        if (j->type == urdf::Joint::PRISMATIC) motion.p = qi * axis;
        else motion.R = Eigen::AngleAxisd(qi, axis.normalized()).toRotationMatrix();
      }
      X[c->name] = X.at(l->name) * fromUrdf(j->parent_to_joint_origin_transform) * motion;
      todo.push_back(c);
    }
  }
  return X;
}

UrdfOptions floatingBase() {
  UrdfOptions o;
  o.floating_base = true;
  return o;
}

/// The robot files shipped in robots/ (every one, so a new file is covered).
std::vector<std::pair<std::string, Model>> shippedRobots() {
  std::vector<std::pair<std::string, Model>> r;
  for (const auto& e : std::filesystem::directory_iterator(test::sourcePath("robots")))
    if (e.path().extension() == ".yaml") r.emplace_back(e.path().filename().string(), loadRobot(e.path().string()));
  return r;
}

std::vector<std::pair<std::string, Model>> robotsToCheck() {
  std::vector<std::pair<std::string, Model>> r = shippedRobots();
  for (const auto& [label, m] : test::allTestRobots()) r.emplace_back(label, m);
  return r;
}

TEST(ExportUrdfForRos, FloatingBaseLinksAreWhereTheForwardKinematicsPutsThemOnTheChassis) {
  std::mt19937 rng(70);
  for (const auto& [label, m] : robotsToCheck()) {
    const urdf::ModelInterfaceSharedPtr u = parsed(exportUrdfWith(m, floatingBase()));
    ASSERT_TRUE(u) << label << ": urdfdom refuses the floating-base URDF";
    EXPECT_EQ(u->getRoot()->name, m.body_names[Model::kChassisBody]) << label;
    EXPECT_FALSE(u->getLink("world")) << label;
    for (int i = 0; i < Model::kBaseDofs; ++i) EXPECT_FALSE(u->getJoint(m.joint_names[i])) << label;
    Data d(m);
    for (int s = 0; s < 5; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      ASSERT_EQ(forwardKinematics(m, d, q), Status::Ok);
      const std::map<std::string, SE3> X = linkPoses(*u, m, q);
      const SE3 chassis_inv = d.oMi[Model::kChassisBody].inverse();
      std::set<std::string> checked;
      auto expectAt = [&](const std::string& name, const SE3& expected) {
        ASSERT_TRUE(X.count(name)) << label << ": no link " << name;
        EXPECT_LT((X.at(name).p - expected.p).norm(), 1e-12) << label << " " << name;
        EXPECT_LT(rotationDistance(X.at(name).R, expected.R), 1e-12) << label << " " << name;
        checked.insert(name);
      };
      for (int i = Model::kChassisBody; i < m.nv; ++i) expectAt(m.body_names[i], chassis_inv * d.oMi[i]);
      for (std::size_t f = 0; f < m.frames.size(); ++f)
        if (m.frames[f].body >= Model::kChassisBody) expectAt(m.frames[f].name, chassis_inv * d.oMf[f]);
      EXPECT_EQ(checked.size(), X.size()) << label << ": links that are neither a body nor a frame";
    }
  }
}

TEST(ExportUrdfForRos, EveryBodyThePhysicsModelDrawsHasItsShapesAsVisuals) {
  for (const auto& [label, m] : robotsToCheck()) {
    for (const bool floating : {false, true}) {
      UrdfOptions o;
      o.floating_base = floating;
      const urdf::ModelInterfaceSharedPtr u = parsed(exportUrdfWith(m, o));
      ASSERT_TRUE(u) << label;
      // The arm: each body has a visual; a capsule to each child joint becomes a
      // cylinder from the body's origin to that joint (and two spheres).
      const double r = o.shapes.link_radius;
      for (int i = m.n_base; i < m.nv; ++i) {
        const urdf::LinkConstSharedPtr l = u->getLink(m.body_names[i]);
        ASSERT_TRUE(l) << label << " " << m.body_names[i];
        EXPECT_FALSE(l->visual_array.empty()) << label << ": link " << l->name << " has no visual";
        for (int c = 0; c < m.nv; ++c) {
          if (m.parent[c] != i || m.joint_placement[c].p.norm() < r) continue;
          const Vec3 to = m.joint_placement[c].p;
          bool found = false;
          for (const urdf::VisualSharedPtr& v : l->visual_array) {
            if (v->geometry->type != urdf::Geometry::CYLINDER) continue;
            const auto& cyl = static_cast<const urdf::Cylinder&>(*v->geometry);
            const SE3 X = fromUrdf(v->origin);
            const Vec3 a = X.act(Vec3(0, 0, -cyl.length / 2)), b = X.act(Vec3(0, 0, cyl.length / 2));
            found = found || (std::abs(cyl.radius - r) < 1e-12 &&
                              std::min(a.norm() + (b - to).norm(), b.norm() + (a - to).norm()) < 1e-9);
          }
          EXPECT_TRUE(found) << label << ": no cylinder from " << l->name << " to joint " << m.joint_names[c];
        }
      }
      // Every visual has a colour rviz can show.
      std::vector<urdf::LinkSharedPtr> links;
      u->getLinks(links);
      std::size_t n_visuals = 0;
      for (const auto& l : links)
        for (const urdf::VisualSharedPtr& v : l->visual_array) {
          ++n_visuals;
          ASSERT_TRUE(v->material) << label << " " << l->name;
          EXPECT_GT(v->material->color.a, 0.0) << label << " " << l->name;
        }
      if (m.wheels.empty()) continue;
      // With wheels: the chassis carries the shell, the pedestal and the wheels with
      // their rollers, one visual per MJCF geom (a capsule: three; the floor: none).
      const std::string mjcf = exportMjcfMecanum(m, o.shapes);
      std::size_t expected = 0;
      for (std::size_t k = mjcf.find("<geom", mjcf.find("<worldbody>")); k != std::string::npos;
           k = mjcf.find("<geom", k + 1)) {
        const std::string g = mjcf.substr(k, mjcf.find('>', k) - k);
        if (g.find("type=\"plane\"") != std::string::npos) continue;
        const bool capsule = g.find("type=\"capsule\"") != std::string::npos || g.find("class=\"roller\"") != std::string::npos;
        expected += capsule ? 3 : 1;
      }
      EXPECT_EQ(n_visuals, expected) << label;
      EXPECT_GE(u->getLink(m.body_names[Model::kChassisBody])->visual_array.size(), 1 + m.wheels.size()) << label;
    }
  }
}

TEST(ExportUrdfForRos, WithoutVisualsOnlyTheKinematicsAndInertiasAreWritten) {
  const Model m = loadDefaultRobot();
  UrdfOptions o;
  o.visuals = false;
  const std::string text = exportUrdfWith(m, o);
  EXPECT_EQ(text.find("<visual>"), std::string::npos);
  EXPECT_EQ(text.find("<material"), std::string::npos);
  expectSameRobot(m, loadRobotUrdf(text, "no visuals"), "no visuals");
}

TEST(ExportUrdfForRos, FloatingBaseNeedsAMobileBase) {
  const Model arm = armOnly(loadDefaultRobot());
  try {
    (void)exportUrdfWith(arm, floatingBase());
    FAIL() << "a fixed-base arm exported with a floating base";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("floating base"), std::string::npos) << e.what();
  }
}

TEST(ExportUrdfForRos, FloatingBaseEscapesNames) {
  int a = -1;
  ModelBuilder b = specialNamesRobot("chassis<1>", a);
  b.addFrame("tip 'A'", a, SE3(Mat3::Identity(), Vec3(0, 0, 0.3)));
  b.setSpecialFrames("", "tip 'A'", "tip 'A'");
  const Model m = b.build();
  const std::string text = exportUrdfWith(m, floatingBase());
  ASSERT_TRUE(checkXml(text).ok) << checkXml(text).error;
  const urdf::ModelInterfaceSharedPtr u = parsed(text);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->getName(), m.name);
  EXPECT_EQ(u->getRoot()->name, "chassis<1>");
  ASSERT_TRUE(u->getLink("link&1"));
  EXPECT_FALSE(u->getLink("link&1")->visual_array.empty());
  EXPECT_TRUE(u->getJoint("joint<1>"));
  EXPECT_TRUE(u->getLink("tip 'A'"));
}

}  // namespace
}  // namespace omniwbc
