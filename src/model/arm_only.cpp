#include "omniwbc/model/arm_only.hpp"

#include "omniwbc/core/error.hpp"

namespace omniwbc {

Model armOnly(const Model& in) {
  if (in.n_base != Model::kBaseDofs) throw Error(in.source, "armOnly: the model has no mobile base");
  Model m;
  m.name = in.name + "_arm";
  m.source = in.source;
  m.n_base = 0;
  m.gravity = in.gravity;
  const int off = in.n_base;
  // V at the origin of S: the chassis frame is the world.
  const SE3 chassis(Mat3::Identity(), Vec3::Zero());
  for (int i = off; i < in.nv; ++i) {
    const int p = in.parent[i];
    m.joint_names.push_back(in.joint_names[i]);
    m.body_names.push_back(in.body_names[i]);
    m.parent.push_back(p == Model::kChassisBody ? -1 : p - off);
    m.joint_placement.push_back(p == Model::kChassisBody ? chassis * in.joint_placement[i] : in.joint_placement[i]);
    m.joint_type.push_back(in.joint_type[i]);
    m.joint_axis.push_back(in.joint_axis[i]);
    m.body_inertia.push_back(in.body_inertia[i]);
    m.limits.push_back(in.limits[i]);
  }
  m.nv = in.nv - off;
  auto remap = [&](int f) {
    if (f < 0 || in.frames[f].body < off) return -1;
    for (std::size_t k = 0; k < m.frames.size(); ++k)
      if (m.frames[k].name == in.frames[f].name) return static_cast<int>(k);
    return -1;
  };
  for (const auto& f : in.frames)
    if (f.body >= off) m.frames.push_back({f.name, f.body - off, f.placement});
  m.flange_frame = remap(in.flange_frame);
  m.tool_frame = remap(in.tool_frame);
  m.wheel_matrix.resize(0, 3);
  m.wheel_matrix_pinv.resize(3, 0);
  return m;
}

}  // namespace omniwbc
