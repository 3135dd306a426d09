// omniwbc::core alone (Eigen only): a planar base carrying a two-link arm,
// built in code; the tool position against the closed form.
#include <cmath>
#include <cstdio>

#include <omniwbc/kinematics/forward_kinematics.hpp>
#include <omniwbc/model/data.hpp>
#include <omniwbc/model/model_builder.hpp>

int main() {
  using namespace omniwbc;
  ModelBuilder b("two_link", "consumer");
  b.addPlanarBase(0.3, "chassis");
  b.addInertia(Model::kChassisBody, Inertia{50.0, Vec3::Zero(), Mat3::Identity() * 2.0});
  JointLimits lim;
  const int l1 = b.addJoint("j1", "link1", Model::kChassisBody, SE3(), JointType::Revolute, Vec3::UnitZ(), lim);
  const int l2 = b.addJoint("j2", "link2", l1, SE3(Mat3::Identity(), Vec3(0.5, 0, 0)), JointType::Revolute,
                            Vec3::UnitZ(), lim);
  b.addInertia(l1, Inertia{1.0, Vec3(0.25, 0, 0), Mat3::Identity() * 0.01});
  b.addInertia(l2, Inertia{1.0, Vec3(0.15, 0, 0), Mat3::Identity() * 0.01});
  b.addFrame("tool", l2, SE3(Mat3::Identity(), Vec3(0.3, 0, 0)));
  b.setSpecialFrames("", "tool", "tool");
  const ModelPtr model = shareModel(b.build());
  Data data(*model);
  if (check(*model, data) != Status::Ok) return 1;
  Eigen::VectorXd q(5);
  q << 1.0, -0.5, 0.3, 0.4, -0.9;  // x_v, y_v, phi_v, q1, q2
  if (forwardKinematics(*model, data, q) != Status::Ok) return 1;
  const Vec3 p = data.oMf[model->tool_frame].p;
  const double a1 = 0.3 + 0.4, a2 = a1 - 0.9;
  const Vec3 expected(1.0 + 0.5 * std::cos(a1) + 0.3 * std::cos(a2), -0.5 + 0.5 * std::sin(a1) + 0.3 * std::sin(a2), 0.3);
  std::printf("consumer_core: tool at %.6f %.6f %.6f (closed form %.6f %.6f %.6f)\n", p.x(), p.y(), p.z(), expected.x(),
              expected.y(), expected.z());
  return (p - expected).norm() < 1e-12 ? 0 : 1;
}
