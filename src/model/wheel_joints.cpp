#include "omniwbc/model/wheel_joints.hpp"

#include "omniwbc/core/error.hpp"

namespace omniwbc {

namespace {
/// Removes a part (both expressed in the same frame) from a lumped inertia.
Inertia subtract(const Inertia& total, const Inertia& part) {
  const double m = total.mass - part.mass;
  if (!(m > 0)) throw Error("withWheelJoints", "the wheels weigh as much as the chassis lump");
  const Mat3 I_O = total.aboutOrigin() - part.aboutOrigin();
  const Vec3 c = (total.mass * total.com - part.mass * part.com) / m;
  return {m, c, I_O - m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose())};
}
}  // namespace

Model withWheelJoints(const Model& in) {
  const int nw = static_cast<int>(in.wheels.size());
  if (nw == 0 || in.n_base != Model::kBaseDofs) throw Error(in.source, "withWheelJoints: the robot has no mecanum wheels");
  Model m = in;
  m.n_base = Model::kBaseDofs + nw;
  m.nv = in.nv + nw;
  auto insertAt = [&](auto& vec, auto value_of) {
    auto copy = vec;
    vec.clear();
    for (int i = 0; i < Model::kBaseDofs; ++i) vec.push_back(copy[i]);
    for (int w = 0; w < nw; ++w) vec.push_back(value_of(w));
    for (int i = Model::kBaseDofs; i < in.nv; ++i) vec.push_back(copy[i]);
  };
  insertAt(m.joint_names, [&](int w) { return in.wheels[w].name + "_spin"; });
  insertAt(m.body_names, [&](int w) { return in.wheels[w].name + "_body"; });
  insertAt(m.parent, [&](int) { return Model::kChassisBody; });
  insertAt(m.joint_placement, [&](int w) { return SE3(Mat3::Identity(), in.wheels[w].position); });
  insertAt(m.joint_type, [&](int) { return JointType::Revolute; });
  insertAt(m.joint_axis, [&](int) { return Vec3(Vec3::UnitY()); });
  insertAt(m.body_inertia, [&](int w) { return in.wheels[w].inertia; });
  insertAt(m.limits, [&](int) { return JointLimits{}; });
  for (int i = Model::kBaseDofs + nw; i < m.nv; ++i)
    if (m.parent[i] >= Model::kBaseDofs) m.parent[i] += nw;
  Inertia chassis = in.body_inertia[Model::kChassisBody];
  for (const auto& w : in.wheels)
    if (w.inertia.mass > 0) chassis = subtract(chassis, w.inertia.expressedIn(SE3(Mat3::Identity(), w.position)));
  m.body_inertia[Model::kChassisBody] = chassis;
  for (auto& f : m.frames)
    if (f.body >= Model::kBaseDofs) f.body += nw;
  m.name = in.name + "_wheels";
  return m;
}

}  // namespace omniwbc
