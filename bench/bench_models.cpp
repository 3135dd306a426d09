#include "bench_models.hpp"

#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/model/arm_only.hpp"
#include "omniwbc/model/model_builder.hpp"

namespace omniwbc::bench {

Model rbkairos10() { return loadDefaultRobot(); }
Model panda7() { return armOnly(loadDefaultRobot()); }

Model pandaLikeChain(int n) {
  const Model panda = loadDefaultRobot();
  ModelBuilder b("chain" + std::to_string(n), "<generated>");
  b.addPlanarBase(0.345, "chassis");
  int parent = Model::kChassisBody;
  for (int i = 0; i < n; ++i) {
    const int src = Model::kBaseDofs + i % 7;
    const SE3 X = i == 0 ? panda.joint_placement[Model::kBaseDofs] : panda.joint_placement[src];
    parent = b.addJoint("j" + std::to_string(i), "l" + std::to_string(i), parent, X, JointType::Revolute,
                        Vec3::UnitZ(), panda.limits[src]);
    b.addInertia(parent, panda.body_inertia[src]);
    b.addFrame("l" + std::to_string(i), parent, SE3::Identity());
  }
  b.addFrame("tip", parent, SE3(Mat3::Identity(), Vec3(0, 0, 0.107)));
  b.setSpecialFrames("", "tip", "tip");
  return armOnly(b.build());
}

}  // namespace omniwbc::bench
