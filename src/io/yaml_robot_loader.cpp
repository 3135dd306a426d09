// Reader of the omniwbc robot format (docs/robot-format.md).
#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/model/model_builder.hpp"
#include "yaml_reader.hpp"

namespace omniwbc {

namespace {
using detail::YamlReader;

enum class DhConvention { Modified, Standard };

/// Reads the xyz and rpy keys of a mapping (other keys are checked by the caller).
SE3 readPose(const YamlReader& rd, const YAML::Node& n, const std::string& path) {
  return {rpyToRotation(rd.vec3(rd.require(n, "rpy", path), YamlReader::join(path, "rpy"))),
          rd.vec3(rd.require(n, "xyz", path), YamlReader::join(path, "xyz"))};
}

JointLimits readLimits(const YamlReader& rd, const YAML::Node& n, const std::string& path) {
  rd.allowOnly(n, path, {"q_min", "q_max", "qd_max", "qdd_max", "tau_max", "taud_max"});
  JointLimits L;
  auto num = [&](const char* k) { return rd.number(rd.require(n, k, path), YamlReader::join(path, k), true); };
  L.q_min = num("q_min");
  L.q_max = num("q_max");
  L.qd_max = num("qd_max");
  L.tau_max = num("tau_max");
  if (n["qdd_max"]) L.qdd_max = num("qdd_max");
  if (n["taud_max"]) L.taud_max = num("taud_max");
  if (L.q_min > L.q_max)
    rd.fail(n, path, fmt::format("q_min > q_max ({} > {})", L.q_min, L.q_max));
  for (auto [k, v] : {std::pair{"qd_max", L.qd_max}, {"qdd_max", L.qdd_max}, {"tau_max", L.tau_max},
                      {"taud_max", L.taud_max}})
    if (!(v > 0)) rd.fail(n[k], YamlReader::join(path, k), "must be > 0");
  return L;
}

struct ArmRow {
  std::string joint, link, parent;
  JointType type = JointType::Revolute;
  double a = 0, d = 0, alpha = 0, theta = 0;
  JointLimits limits;
  Inertia inertia;
  YAML::Node node;
  std::string path;
};

/// Orders rows so every parent precedes its children; detects unknown parents and loops.
std::vector<int> topologicalOrder(const YamlReader& rd, const std::vector<ArmRow>& rows) {
  std::map<std::string, int> by_link;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    if (!by_link.emplace(rows[i].link, i).second)
      rd.fail(rows[i].node, rows[i].path + ".link", "duplicate link name '" + rows[i].link + "'");
  }
  std::vector<int> parent(rows.size(), -1);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    if (rows[i].parent.empty()) continue;
    const auto it = by_link.find(rows[i].parent);
    if (it == by_link.end())
      rd.fail(rows[i].node, rows[i].path + ".parent", "unknown parent link '" + rows[i].parent + "'");
    parent[i] = it->second;
  }
  std::vector<int> order, state(rows.size(), 0);  // 0 new, 1 visiting, 2 done
  std::function<void(int, std::vector<std::string>&)> visit = [&](int i, std::vector<std::string>& chain) {
    if (state[i] == 2) return;
    chain.push_back(rows[i].link);
    if (state[i] == 1) {
      std::string loop;
      for (const auto& l : chain) loop += (loop.empty() ? "" : " -> ") + l;
      rd.fail(rows[i].node, rows[i].path + ".parent", "kinematic loop: " + loop);
    }
    state[i] = 1;
    if (parent[i] >= 0) visit(parent[i], chain);
    state[i] = 2;
    order.push_back(i);
    chain.pop_back();
  };
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    std::vector<std::string> chain;
    visit(i, chain);
  }
  return order;
}

/// Splits a DH row into the fixed transform before the joint, the joint, and the
/// fixed transform after it, so that the body frame is the joint frame.
/// Modified DH (eq. 2.21): RotX(alpha) TransX(a) RotZ(theta) TransZ(d), body = link frame.
/// Standard DH: RotZ(theta) TransZ(d) TransX(a) RotX(alpha), link frame = body * post.
void dhSplit(DhConvention c, const ArmRow& r, SE3& pre, SE3& post) {
  const SE3 rz(rotZ(r.theta), Vec3::Zero()), tz(Mat3::Identity(), Vec3(0, 0, r.d));
  const SE3 rx(rotX(r.alpha), Vec3::Zero()), tx(Mat3::Identity(), Vec3(r.a, 0, 0));
  if (c == DhConvention::Modified) {
    pre = rx * tx * rz * tz;
    post = SE3::Identity();
  } else if (r.type == JointType::Revolute) {
    pre = rz;
    post = tz * tx * rx;
  } else {
    pre = rz * tz;
    post = tx * rx;
  }
}
}  // namespace

Model loadRobotYaml(const std::string& text, const std::string& source) {
  YamlReader rd(source);
  const YAML::Node root = rd.parse(text);
  rd.allowOnly(root, "", {"format", "name", "gravity", "base", "arm", "frames", "points_of_interest"});
  const std::string format = rd.text(rd.require(root, "format", ""), "format");
  if (format != "omniwbc-robot/1") rd.fail(root["format"], "format", "expected 'omniwbc-robot/1'");
  const std::string name = rd.text(rd.require(root, "name", ""), "name");

  // Base (section 2.2.2).
  const YAML::Node base = rd.require(root, "base", "");
  rd.allowOnly(base, "base", {"name", "height", "inertial", "wheels"});
  const std::string chassis = rd.text(rd.require(base, "name", "base"), "base.name");
  const double h = rd.number(rd.require(base, "height", "base"), "base.height");
  ModelBuilder b(name, source);
  b.addPlanarBase(h, chassis);
  b.setGravity(rd.vec3(rd.require(root, "gravity", ""), "gravity"));
  b.addInertia(Model::kChassisBody, rd.inertial(rd.require(base, "inertial", "base"), "base.inertial"));
  const YAML::Node wheels = rd.require(base, "wheels", "base");
  rd.requireSequence(wheels, "base.wheels");
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const std::string p = fmt::format("base.wheels[{}]", i);
    const YAML::Node w = wheels[i];
    rd.allowOnly(w, p, {"name", "position", "radius", "roller_angle", "inertial"});
    MecanumWheel mw;
    mw.name = rd.text(rd.require(w, "name", p), p + ".name");
    mw.position = rd.vec3(rd.require(w, "position", p), p + ".position");
    mw.radius = rd.number(rd.require(w, "radius", p), p + ".radius");
    if (!(mw.radius > 0)) rd.fail(w["radius"], p + ".radius", "must be > 0");
    mw.roller_angle = rd.number(rd.require(w, "roller_angle", p), p + ".roller_angle");
    if (w["inertial"]) mw.inertia = rd.inertial(w["inertial"], p + ".inertial");
    b.addWheel(mw);
    b.addFrame(mw.name, Model::kChassisBody, SE3(Mat3::Identity(), mw.position));
  }

  // Arm (section 2.2.1).
  const YAML::Node arm = rd.require(root, "arm", "");
  rd.allowOnly(arm, "arm", {"name", "convention", "mount", "joints", "flange", "tool"});
  const std::string arm_base = rd.text(rd.require(arm, "name", "arm"), "arm.name");
  const std::string conv = rd.text(rd.require(arm, "convention", "arm"), "arm.convention");
  DhConvention convention;
  if (conv == "modified_dh") convention = DhConvention::Modified;
  else if (conv == "standard_dh") convention = DhConvention::Standard;
  else rd.fail(arm["convention"], "arm.convention", "must be 'modified_dh' or 'standard_dh', got '" + conv + "'");
  const YAML::Node mount_node = rd.require(arm, "mount", "arm");
  rd.allowOnly(mount_node, "arm.mount", {"xyz", "rpy"});
  const SE3 mount = readPose(rd, mount_node, "arm.mount");
  b.addFrame(arm_base, Model::kChassisBody, mount);

  const YAML::Node joints = rd.require(arm, "joints", "arm");
  rd.requireSequence(joints, "arm.joints");
  if (joints.size() == 0) rd.fail(joints, "arm.joints", "must list at least one joint");
  std::vector<ArmRow> rows;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    ArmRow r;
    r.path = fmt::format("arm.joints[{}]", i);
    r.node = joints[i];
    rd.allowOnly(r.node, r.path, {"name", "link", "parent", "type", "dh", "limits", "inertial"});
    r.joint = rd.text(rd.require(r.node, "name", r.path), r.path + ".name");
    r.link = rd.text(rd.require(r.node, "link", r.path), r.path + ".link");
    if (r.node["parent"]) r.parent = rd.text(r.node["parent"], r.path + ".parent");
    else if (i > 0) r.parent = rows.back().link;
    const std::string type = rd.text(rd.require(r.node, "type", r.path), r.path + ".type");
    if (type == "revolute") r.type = JointType::Revolute;
    else if (type == "prismatic") r.type = JointType::Prismatic;
    else rd.fail(r.node["type"], r.path + ".type", "must be 'revolute' or 'prismatic', got '" + type + "'");
    const YAML::Node dh = rd.require(r.node, "dh", r.path);
    const std::string dp = r.path + ".dh";
    rd.allowOnly(dh, dp, {"a", "d", "alpha", "theta"});
    r.a = rd.number(rd.require(dh, "a", dp), dp + ".a");
    r.d = rd.number(rd.require(dh, "d", dp), dp + ".d");
    r.alpha = rd.number(rd.require(dh, "alpha", dp), dp + ".alpha");
    r.theta = rd.number(rd.require(dh, "theta", dp), dp + ".theta");
    r.limits = readLimits(rd, rd.require(r.node, "limits", r.path), r.path + ".limits");
    r.inertia = rd.inertial(rd.require(r.node, "inertial", r.path), r.path + ".inertial");
    rows.push_back(r);
  }
  std::map<std::string, std::pair<int, SE3>> link_body_post;  // link -> (body, post transform)
  for (const int i : topologicalOrder(rd, rows)) {
    const ArmRow& r = rows[i];
    SE3 pre, post;
    dhSplit(convention, r, pre, post);
    int parent_body = Model::kChassisBody;
    SE3 parent_frame = mount;
    if (!r.parent.empty()) {
      const auto& pb = link_body_post.at(r.parent);
      parent_body = pb.first;
      parent_frame = pb.second;
    }
    // The body frame is the joint frame: the link frame itself in modified DH.
    const bool same = post.R.isIdentity(0.0) && post.p.isZero(0.0);
    const int body = b.addJoint(r.joint, same ? r.link : r.link + "_joint", parent_body, parent_frame * pre,
                                r.type, Vec3::UnitZ(), r.limits);
    b.addInertia(body, r.inertia.expressedIn(post));  // the link's inertial is given in its DH frame
    b.addFrame(r.link, body, post);
    link_body_post[r.link] = {body, post};
  }

  // Flange and tool, then extra frames.
  std::map<std::string, std::pair<int, SE3>> frames;  // name -> (body, placement)
  for (const auto& [link, bp] : link_body_post) frames[link] = bp;
  frames[arm_base] = {Model::kChassisBody, mount};
  frames[chassis] = {Model::kChassisBody, SE3::Identity()};
  // Frame specs are resolved in passes, so a frame may name any other as parent.
  struct Spec {
    YAML::Node node;
    std::string path, default_parent;
  };
  std::vector<Spec> pending{{rd.require(arm, "flange", "arm"), "arm.flange", rows.back().link},
                            {rd.require(arm, "tool", "arm"), "arm.tool", ""}};
  if (root["frames"]) {
    rd.requireSequence(root["frames"], "frames");
    for (std::size_t i = 0; i < root["frames"].size(); ++i)
      pending.push_back({root["frames"][i], fmt::format("frames[{}]", i), ""});
  }
  std::vector<std::string> names;
  for (auto& sp : pending) {
    rd.allowOnly(sp.node, sp.path, {"name", "parent", "xyz", "rpy", "inertial"});
    names.push_back(rd.text(rd.require(sp.node, "name", sp.path), sp.path + ".name"));
    if (frames.count(names.back()))
      rd.fail(sp.node["name"], sp.path + ".name", "duplicate frame name '" + names.back() + "'");
  }
  const std::string flange = names[0], tool = names[1];
  pending[1].default_parent = flange;
  std::vector<bool> done(pending.size(), false);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (done[i]) continue;
      const Spec& sp = pending[i];
      const std::string parent = sp.node["parent"] ? rd.text(sp.node["parent"], sp.path + ".parent")
                                                   : sp.default_parent;
      if (parent.empty()) rd.fail(sp.node, sp.path + ".parent", "is missing");
      const auto it = frames.find(parent);
      if (it == frames.end()) continue;
      const SE3 X = it->second.second * readPose(rd, sp.node, sp.path);
      if (sp.node["inertial"])
        b.addInertia(it->second.first, rd.inertial(sp.node["inertial"], sp.path + ".inertial").expressedIn(X));
      if (!frames.emplace(names[i], std::pair{it->second.first, X}).second)
        rd.fail(sp.node["name"], sp.path + ".name", "duplicate frame name '" + names[i] + "'");
      b.addFrame(names[i], it->second.first, X);
      done[i] = progress = true;
    }
  }
  // Report a frame whose parent is truly unknown before those waiting on it.
  auto parentOf = [&](const Spec& sp) {
    return sp.node["parent"] ? sp.node["parent"].Scalar() : sp.default_parent;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (done[i]) continue;
      const bool waits_on_pending = std::find(names.begin(), names.end(), parentOf(pending[i])) != names.end();
      if (pass == 0 && waits_on_pending) continue;
      rd.fail(pending[i].node, pending[i].path + ".parent",
              "unknown link or frame '" + parentOf(pending[i]) + "'" + (waits_on_pending ? " (a loop of frames)" : ""));
    }
  b.setSpecialFrames(arm_base, flange, tool);
  Model model = b.build();
  if (root["points_of_interest"])
    model.points_of_interest = readPointsOfInterest(rd, root["points_of_interest"], "points_of_interest", model);
  return model;
}

Model loadRobot(const std::string& path) {
  const std::string text = detail::readTextFile(path, "robot file");
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".urdf" || ext == ".xml") return loadRobotUrdf(text, path);
  return loadRobotYaml(text, path);
}

Model loadDefaultRobot() { return loadRobotYaml(defaultRobotYaml(), "<embedded rbkairos_panda.yaml>"); }

}  // namespace omniwbc
