// The readers' size limits (docs/robot-format.md, docs/reliability.md "Reader
// limits"): a robot's cost grows linearly with its joints, and the limits on
// joints and nesting are refused with the file and the limit, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/model/model_builder.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc {
namespace {

/// A mecanum base and an arm of n revolute joints in a chain (scripts/gen_chain.py writes the same).
std::string urdfChain(int n) {
  const char* inertial =
      R"(<inertial><mass value="0.01"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>)";
  std::string x = R"(<?xml version="1.0"?><robot name="chain"><link name="world"/>)";
  for (const char* l : {"sx", "sy", "chassis"}) x += fmt::format(R"(<link name="{}">{}</link>)", l, inertial);
  x += R"(<joint name="base_x" type="prismatic"><parent link="world"/><child link="sx"/><origin xyz="0 0 0.3"/>
<axis xyz="1 0 0"/><limit lower="-100" upper="100" effort="1000" velocity="1"/></joint>
<joint name="base_y" type="prismatic"><parent link="sx"/><child link="sy"/><axis xyz="0 1 0"/>
<limit lower="-100" upper="100" effort="1000" velocity="1"/></joint>
<joint name="base_yaw" type="continuous"><parent link="sy"/><child link="chassis"/><axis xyz="0 0 1"/></joint>)";
  std::string parent = "chassis";
  for (int i = 0; i < n; ++i) {
    x += fmt::format(R"(<link name="l{}">{}</link>)", i, inertial);
    x += fmt::format(R"(<joint name="j{0}" type="revolute"><parent link="{1}"/><child link="l{0}"/>)"
                     R"(<origin xyz="0.01 0 0.01" rpy="0.1 0 0"/><axis xyz="0 0 1"/>)"
                     R"(<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>)",
                     i, parent);
    parent = fmt::format("l{}", i);
  }
  return x + "</robot>";
}

/// The same robot in the omniwbc format; `reverse` lists the rows after the first tip first.
std::string yamlChain(int n, bool reverse = false) {
  std::vector<std::string> rows;
  for (int i = 0; i < n; ++i)
    rows.push_back(fmt::format(
        "    - {{name: j{0}, link: l{0},{1} type: revolute, dh: {{a: 0.01, d: 0.01, alpha: 0.1, theta: 0}},\n"
        "       limits: {{q_min: -1, q_max: 1, qd_max: 1, tau_max: 10}},\n"
        "       inertial: {{mass: 0.01, com: [0, 0, 0], inertia: [1e-4, 0, 0, 1e-4, 0, 1e-4]}}}}\n",
        i, reverse && i > 0 ? fmt::format(" parent: l{},", i - 1) : ""));
  if (reverse) std::reverse(rows.begin() + 1, rows.end());
  std::string y = R"(format: omniwbc-robot/1
name: chain
gravity: [0, 0, -9.81]
base:
  name: chassis
  height: 0.3
  inertial: {mass: 100, com: [0, 0, 0], inertia: [1, 0, 0, 1, 0, 1]}
  wheels:
    - {name: w1, position: [0.2, 0.2, -0.2], radius: 0.1, roller_angle: -pi/4}
    - {name: w2, position: [0.2, -0.2, -0.2], radius: 0.1, roller_angle: pi/4}
    - {name: w3, position: [-0.2, -0.2, -0.2], radius: 0.1, roller_angle: -pi/4}
    - {name: w4, position: [-0.2, 0.2, -0.2], radius: 0.1, roller_angle: pi/4}
arm:
  name: arm_base
  convention: modified_dh
  mount: {xyz: [0, 0, 0.3], rpy: [0, 0, 0]}
  joints:
)";
  for (const auto& r : rows) y += r;
  return y + "  flange: {name: flange, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n  tool: {name: tool, xyz: [0, 0, 0.1], rpy: [0, 0, 0]}\n";
}

/// Bytes allocated while building a chain of n arm joints in code.
std::size_t builderBytes(int n) {
  ModelBuilder b("chain", "chain");
  b.addPlanarBase(0.3, "chassis");
  int parent = Model::kChassisBody;
  for (int i = 0; i < n; ++i)
    parent = b.addJoint(fmt::format("joint_{:06d}", i), fmt::format("link_{:06d}", i), parent,
                        SE3(Mat3::Identity(), Vec3(0, 0, 0.01)), JointType::Revolute, Vec3::UnitZ(), JointLimits{});
  b.setSpecialFrames("", "", "");
  const test::AllocationScope scope;
  const Model m = b.build();
  EXPECT_EQ(m.nv, n + Model::kBaseDofs);
  return scope.bytes();
}

template <class Load>
std::size_t loadBytes(Load load) {
  const test::AllocationScope scope;
  const Model m = load();
  EXPECT_GT(m.nv, Model::kBaseDofs);
  return scope.bytes();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

// A chain of 2n joints takes at most 2.5 times the bytes of n: linear (quadratic
// gives 4x). Measured before the fix (Model::support held every body's
// ancestors): build() of 1000 joints 3.9x the bytes of 500.
TEST(RobotSize, BuildingAChainIsLinearInItsLength) {
  const double ratio = static_cast<double>(builderBytes(1000)) / static_cast<double>(builderBytes(500));
  EXPECT_LT(ratio, 2.5) << ratio;
  EXPECT_GT(ratio, 1.5) << ratio;
}

TEST(RobotSize, LoadingAChainIsLinearInItsLength) {
  const auto urdf = [](int n) { return loadBytes([&] { return loadRobotUrdf(urdfChain(n), "chain.urdf"); }); };
  const double urdf_ratio = static_cast<double>(urdf(990)) / static_cast<double>(urdf(495));
  EXPECT_LT(urdf_ratio, 2.5) << urdf_ratio;
  const auto yaml = [](int n, bool reverse) {
    return loadBytes([&] { return loadRobotYaml(yamlChain(n, reverse), "chain.yaml"); });
  };
  for (const bool reverse : {false, true}) {
    const double yaml_ratio = static_cast<double>(yaml(1000, reverse)) / static_cast<double>(yaml(500, reverse));
    EXPECT_LT(yaml_ratio, 2.5) << yaml_ratio << " reverse " << reverse;
  }
}

TEST(RobotSize, TooManyJointsAreRefusedNamingTheFileAndTheLimit) {
  EXPECT_NO_THROW(loadRobotYaml(yamlChain(1000), "chain.yaml"));
  const std::string yaml = errorOf([] { loadRobotYaml(yamlChain(1001), "chain.yaml"); });
  EXPECT_EQ(yaml.rfind("chain.yaml:", 0), 0u) << yaml;
  EXPECT_NE(yaml.find("arm.joints"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("more than 1000 joints"), std::string::npos) << yaml;
  // 21,000 rows tip first (46 values a row: within the readers' value limit).
  const std::string deep = errorOf([] { loadRobotYaml(yamlChain(21000, true), "deep_chain.yaml"); });
  EXPECT_NE(deep.find("deep_chain.yaml:"), std::string::npos) << deep.substr(0, 300);
  EXPECT_NE(deep.find("more than 1000 joints"), std::string::npos) << deep.substr(0, 300);
  const std::string urdf = errorOf([] { loadRobotUrdf(urdfChain(10000), "chain.urdf"); });
  EXPECT_EQ(urdf.rfind("chain.urdf:", 0), 0u) << urdf;
  EXPECT_NE(urdf.find("more than 1000 links"), std::string::npos) << urdf;
}

TEST(RobotSize, DeepNestingIsRefusedNotACrash) {
  const int depth = 100000;
  std::string urdf = R"(<?xml version="1.0"?><robot name="deep"><link name="a">)";
  for (int i = 0; i < depth; ++i) urdf += "<x>";
  for (int i = 0; i < depth; ++i) urdf += "</x>";
  urdf += "</link></robot>";
  const std::string u = errorOf([&] { loadRobotUrdf(urdf, "deep.urdf"); });
  EXPECT_EQ(u.rfind("deep.urdf:", 0), 0u) << u;
  EXPECT_NE(u.find("nested more than 64 deep"), std::string::npos) << u;
  for (const auto& [open, close] : {std::pair{"[", "]"}, {"{a: ", "}"}}) {
    std::string yaml = "format: omniwbc-robot/1\nname: deep\ngravity: ";
    for (int i = 0; i < depth; ++i) yaml += open;
    for (int i = 0; i < depth; ++i) yaml += close;
    const std::string y = errorOf([&] { loadRobotYaml(yaml, "deep.yaml"); });
    EXPECT_EQ(y.rfind("deep.yaml:3:", 0), 0u) << y;
    EXPECT_NE(y.find("nested more than 64 deep"), std::string::npos) << y;
  }
  std::string block = "format: omniwbc-robot/1\nname: deep\ngravity:\n";
  for (int i = 0; i < depth / 100; ++i) block += std::string(static_cast<std::size_t>(i) + 1, ' ') + "k:\n";
  const std::string b = errorOf([&] { loadRobotYaml(block, "block.yaml"); });
  EXPECT_EQ(b.rfind("block.yaml:", 0), 0u) << b;
  EXPECT_NE(b.find("nested more than 64 deep"), std::string::npos) << b;
}

TEST(RobotSize, LargeFilesAreRefusedBeforeParsing) {
  const std::string big = yamlChain(3) + "#" + std::string(16u << 20, 'x') + "\n";
  const std::string y = errorOf([&] { loadRobotYaml(big, "big.yaml"); });
  EXPECT_EQ(y.rfind("big.yaml", 0), 0u) << y;
  EXPECT_NE(y.find("more than the limit of 16777216"), std::string::npos) << y;
}

}  // namespace
}  // namespace omniwbc
