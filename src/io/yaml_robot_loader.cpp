// Reader of the omniwbc robot format (docs/robot-format.md).
#include <algorithm>
#include <fstream>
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

// Size limits (docs/robot-format.md): the URDF reader's, so a robot loads from
// either format. Data holds nv x nv matrices: 1000 joints take 3 x 8 MB.
constexpr std::size_t kMaxRobotBytes = 16u << 20;  // 16 MiB
constexpr std::size_t kMaxArmJoints = 1000, kMaxFrames = 1000;

/// Reads the xyz and rpy keys of a mapping (other keys are checked by the caller).
SE3 readPose(const YamlReader& rd, const YAML::Node& n, const std::string& path) {
  return {rpyToRotation(rd.vec3(rd.require(n, "rpy", path), YamlReader::join(path, "rpy"), YamlReader::kMaxAngle, "rad")),
          rd.position(rd.require(n, "xyz", path), YamlReader::join(path, "xyz"))};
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
  // Each row's chain of parents, walked without recursion: rows on the walk are
  // 'visiting'; reaching one again is a loop; the walk is then appended root first.
  std::vector<int> order, state(rows.size(), 0), chain;  // 0 new, 1 visiting, 2 done
  for (int start = 0; start < static_cast<int>(rows.size()); ++start) {
    chain.clear();
    for (int i = start; i >= 0 && state[i] != 2; i = parent[i]) {
      if (state[i] == 1) {
        std::string loop;
        const std::size_t first = static_cast<std::size_t>(std::find(chain.begin(), chain.end(), i) - chain.begin());
        for (std::size_t k = first; k < chain.size(); ++k) loop += rows[chain[k]].link + " -> ";
        rd.fail(rows[i].node, rows[i].path + ".parent", "kinematic loop: " + loop + rows[i].link);
      }
      state[i] = 1;
      chain.push_back(i);
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) state[*it] = 2, order.push_back(*it);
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

// The stages of loadRobotYaml, in file order: each reads one section and adds it to the builder.

/// The header: known top-level keys, the format tag and the robot's name.
std::string readHeader(const YamlReader& rd, const YAML::Node& root) {
  rd.allowOnly(root, "", {"format", "name", "gravity", "base", "arm", "frames", "points_of_interest"});
  const std::string format = rd.text(rd.require(root, "format", ""), "format");
  if (format != "omniwbc-robot/1") rd.fail(root["format"], "format", "expected 'omniwbc-robot/1'");
  return rd.text(rd.require(root, "name", ""), "name");
}

/// The planar base (section 2.2.2, eq. 2.32) with its chassis inertia, and gravity; returns the chassis name.
std::string readBase(const YamlReader& rd, const YAML::Node& root, ModelBuilder& b) {
  const YAML::Node base = rd.require(root, "base", "");
  rd.allowOnly(base, "base", {"name", "height", "inertial", "wheels"});
  const std::string chassis = rd.text(rd.require(base, "name", "base"), "base.name");
  const double h = rd.length(rd.require(base, "height", "base"), "base.height");
  b.addPlanarBase(h, chassis);
  b.setGravity(rd.vec3(rd.require(root, "gravity", ""), "gravity", YamlReader::kMaxGravity, "m/s^2"));
  b.addInertia(Model::kChassisBody, rd.inertial(rd.require(base, "inertial", "base"), "base.inertial"));
  return chassis;
}

/// The mecanum wheels (eq. 2.28), each with a frame of its name at its hub.
void readWheels(const YamlReader& rd, const YAML::Node& base, ModelBuilder& b) {
  const YAML::Node wheels = rd.require(base, "wheels", "base");
  rd.requireSequence(wheels, "base.wheels");
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const std::string p = fmt::format("base.wheels[{}]", i);
    const YAML::Node w = wheels[i];
    rd.allowOnly(w, p, {"name", "position", "radius", "roller_angle", "inertial"});
    MecanumWheel mw;
    mw.name = rd.text(rd.require(w, "name", p), p + ".name");
    mw.position = rd.position(rd.require(w, "position", p), p + ".position");
    mw.radius = rd.length(rd.require(w, "radius", p), p + ".radius");
    if (!(mw.radius > 0)) rd.fail(w["radius"], p + ".radius", "must be > 0");
    mw.roller_angle = rd.angle(rd.require(w, "roller_angle", p), p + ".roller_angle");
    if (w["inertial"]) mw.inertia = rd.inertial(w["inertial"], p + ".inertial");
    b.addWheel(mw);
    b.addFrame(mw.name, Model::kChassisBody, SE3(Mat3::Identity(), mw.position));
  }
}

/// The arm's name, DH convention and mount on the chassis (frame A).
struct ArmMount {
  std::string name;
  DhConvention convention;
  SE3 mount;
};

/// The arm section's header (section 2.2.1): adds the arm base frame A on the chassis.
ArmMount readArmMount(const YamlReader& rd, const YAML::Node& arm, ModelBuilder& b) {
  rd.allowOnly(arm, "arm", {"name", "convention", "mount", "joints", "flange", "tool"});
  ArmMount a;
  a.name = rd.text(rd.require(arm, "name", "arm"), "arm.name");
  a.convention = rd.choice<DhConvention>(rd.require(arm, "convention", "arm"), "arm.convention",
                                         {{"modified_dh", DhConvention::Modified},
                                          {"standard_dh", DhConvention::Standard}});
  const YAML::Node mount_node = rd.require(arm, "mount", "arm");
  rd.allowOnly(mount_node, "arm.mount", {"xyz", "rpy"});
  a.mount = readPose(rd, mount_node, "arm.mount");
  b.addFrame(a.name, Model::kChassisBody, a.mount);
  return a;
}

/// One row of the DH table; its parent defaults to the previous row's link.
ArmRow readArmRow(const YamlReader& rd, const YAML::Node& node, const std::string& path,
                  const std::string& previous_link) {
  ArmRow r;
  r.path = path;
  r.node = node;
  rd.allowOnly(r.node, r.path, {"name", "link", "parent", "type", "dh", "limits", "inertial"});
  r.joint = rd.text(rd.require(r.node, "name", r.path), r.path + ".name");
  r.link = rd.text(rd.require(r.node, "link", r.path), r.path + ".link");
  if (r.node["parent"]) r.parent = rd.text(r.node["parent"], r.path + ".parent");
  else r.parent = previous_link;
  r.type = rd.choice<JointType>(rd.require(r.node, "type", r.path), r.path + ".type",
                                {{"revolute", JointType::Revolute}, {"prismatic", JointType::Prismatic}});
  const YAML::Node dh = rd.require(r.node, "dh", r.path);
  const std::string dp = r.path + ".dh";
  rd.allowOnly(dh, dp, {"a", "d", "alpha", "theta"});
  r.a = rd.length(rd.require(dh, "a", dp), dp + ".a");
  r.d = rd.length(rd.require(dh, "d", dp), dp + ".d");
  r.alpha = rd.angle(rd.require(dh, "alpha", dp), dp + ".alpha");
  r.theta = rd.angle(rd.require(dh, "theta", dp), dp + ".theta");
  r.limits = readLimits(rd, rd.require(r.node, "limits", r.path), r.path + ".limits");
  r.inertia = rd.inertial(rd.require(r.node, "inertial", r.path), r.path + ".inertial");
  return r;
}

/// The DH table (eq. 2.21), at least one row.
std::vector<ArmRow> readArmRows(const YamlReader& rd, const YAML::Node& arm) {
  const YAML::Node joints = rd.require(arm, "joints", "arm");
  rd.requireSequence(joints, "arm.joints");
  if (joints.size() == 0) rd.fail(joints, "arm.joints", "must list at least one joint");
  if (joints.size() > kMaxArmJoints)
    rd.fail(joints, "arm.joints", fmt::format("{} rows: more than {} joints (the limit of the robot reader)",
                                              joints.size(), kMaxArmJoints));
  std::vector<ArmRow> rows;
  for (std::size_t i = 0; i < joints.size(); ++i)
    rows.push_back(readArmRow(rd, joints[i], fmt::format("arm.joints[{}]", i), i > 0 ? rows.back().link : ""));
  return rows;
}

using LinkPlacements = std::map<std::string, std::pair<int, SE3>>;  // link or frame -> (body, placement)

/// Adds a joint and body per row, parents first; returns each link's body and link frame in it.
LinkPlacements addArmBodies(const YamlReader& rd, const std::vector<ArmRow>& rows, const ArmMount& arm,
                            ModelBuilder& b) {
  LinkPlacements link_body_post;  // link -> (body, post transform)
  for (const int i : topologicalOrder(rd, rows)) {
    const ArmRow& r = rows[i];
    SE3 pre, post;
    dhSplit(arm.convention, r, pre, post);
    int parent_body = Model::kChassisBody;
    SE3 parent_frame = arm.mount;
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
  return link_body_post;
}

/// A frame to place: flange, tool or an entry of `frames`, with the parent it takes when it names none.
struct FrameSpec {
  YAML::Node node;
  std::string path, default_parent;
};

/// The flange, the tool and the extra frames, with their names checked against the known frames.
std::vector<FrameSpec> readFrameSpecs(const YamlReader& rd, const YAML::Node& root, const YAML::Node& arm,
                                      const std::string& last_link, const LinkPlacements& frames,
                                      std::vector<std::string>& names) {
  std::vector<FrameSpec> pending{{rd.require(arm, "flange", "arm"), "arm.flange", last_link},
                                 {rd.require(arm, "tool", "arm"), "arm.tool", ""}};
  if (root["frames"]) {
    rd.requireSequence(root["frames"], "frames");
    if (root["frames"].size() > kMaxFrames)
      rd.fail(root["frames"], "frames", fmt::format("{} entries: more than {} frames (the limit of the robot reader)",
                                                    root["frames"].size(), kMaxFrames));
    for (std::size_t i = 0; i < root["frames"].size(); ++i)
      pending.push_back({root["frames"][i], fmt::format("frames[{}]", i), ""});
  }
  for (auto& sp : pending) {
    rd.allowOnly(sp.node, sp.path, {"name", "parent", "xyz", "rpy", "inertial"});
    names.push_back(rd.text(rd.require(sp.node, "name", sp.path), sp.path + ".name"));
    if (frames.count(names.back()))
      rd.fail(sp.node["name"], sp.path + ".name", "duplicate frame name '" + names.back() + "'");
  }
  pending[1].default_parent = names[0];  // the tool sits on the flange unless it names a parent
  return pending;
}

/// Places the frames in passes, so a frame may name any other as parent; returns which were placed.
std::vector<bool> placeFrames(const YamlReader& rd, const std::vector<FrameSpec>& pending,
                              const std::vector<std::string>& names, LinkPlacements& frames, ModelBuilder& b) {
  std::vector<bool> done(pending.size(), false);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (done[i]) continue;
      const FrameSpec& sp = pending[i];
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
  return done;
}

/// Fails on the first frame left unplaced, reporting one whose parent is truly
/// unknown before those waiting on it (a loop of frames).
void checkAllFramesPlaced(const YamlReader& rd, const std::vector<FrameSpec>& pending,
                          const std::vector<std::string>& names, const std::vector<bool>& done) {
  auto parentOf = [&](const FrameSpec& sp) {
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
}

/// Flange, tool and extra frames on the links, the arm base and the chassis; returns {flange, tool}.
std::pair<std::string, std::string> readFrames(const YamlReader& rd, const YAML::Node& root, const YAML::Node& arm,
                                               const std::vector<ArmRow>& rows, const ArmMount& mount,
                                               const std::string& chassis, const LinkPlacements& links,
                                               ModelBuilder& b) {
  LinkPlacements frames = links;  // name -> (body, placement)
  frames[mount.name] = {Model::kChassisBody, mount.mount};
  frames[chassis] = {Model::kChassisBody, SE3::Identity()};
  std::vector<std::string> names;
  const std::vector<FrameSpec> pending = readFrameSpecs(rd, root, arm, rows.back().link, frames, names);
  const std::vector<bool> done = placeFrames(rd, pending, names, frames, b);
  checkAllFramesPlaced(rd, pending, names, done);
  return {names[0], names[1]};
}
}  // namespace

Model loadRobotYaml(const std::string& text, const std::string& source) {
  if (text.size() > kMaxRobotBytes)
    throw Error(source, fmt::format("the file has {} bytes, more than the limit of {} (16 MiB) of the robot reader",
                                    text.size(), kMaxRobotBytes));
  YamlReader rd(source);
  const YAML::Node root = rd.parse(text);
  const std::string name = readHeader(rd, root);
  ModelBuilder b(name, source);
  const std::string chassis = readBase(rd, root, b);
  readWheels(rd, root["base"], b);
  const YAML::Node arm = rd.require(root, "arm", "");
  const ArmMount mount = readArmMount(rd, arm, b);
  const std::vector<ArmRow> rows = readArmRows(rd, arm);
  const LinkPlacements links = addArmBodies(rd, rows, mount, b);
  const auto [flange, tool] = readFrames(rd, root, arm, rows, mount, chassis, links, b);
  b.setSpecialFrames(mount.name, flange, tool);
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
