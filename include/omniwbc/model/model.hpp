#pragma once
// The constant description of a mobile manipulator as a kinematic tree
// (Pinocchio style: Model is constant, Data is the workspace).
//
// Generalized coordinates (eq. 2.37): q = [x_v, y_v, phi_v, q_a]. Bodies are
// stored in topological order and body i is moved by joint i, so body index ==
// velocity index. Bodies 0 and 1 are the massless carriers of the base's
// prismatic x and y joints, body 2 is the chassis whose frame is V (eq. 2.32).
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "omniwbc/model/point_of_interest.hpp"
#include "omniwbc/spatial/inertia.hpp"

namespace omniwbc {

enum class JointType { Revolute, Prismatic };

struct JointLimits {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double q_min = -kInf, q_max = kInf;  ///< position (rad or m)
  double qd_max = kInf;                ///< velocity
  double qdd_max = kInf;               ///< acceleration
  double tau_max = kInf;               ///< torque or force
  double taud_max = kInf;              ///< torque rate
};

/// The support of a body: the body and its ancestors, walked from the body to the
/// root through Model::parent (O(depth), nothing stored: a model's size stays
/// linear in its bodies; docs/reliability.md, "Reader limits").
class SupportRange {
 public:
  class iterator {
   public:
    iterator(const int* parent, int body) : parent_(parent), body_(body) {}
    int operator*() const { return body_; }
    iterator& operator++() {
      body_ = parent_[body_];
      return *this;
    }
    bool operator!=(const iterator& o) const { return body_ != o.body_; }
    bool operator==(const iterator& o) const { return body_ == o.body_; }

   private:
    const int* parent_;
    int body_;
  };
  SupportRange(const int* parent, int body) : parent_(parent), body_(body) {}
  iterator begin() const { return {parent_, body_}; }
  iterator end() const { return {parent_, -1}; }

 private:
  const int* parent_;
  int body_;
};

/// A named frame rigidly attached to a body: ^body_frame T.
struct Frame {
  std::string name;
  int body = 0;
  SE3 placement;
};

/// One mecanum wheel (section 2.2.2). Positive wheel speed = rotation about +y_V,
/// which drives the contact point forward along +x_V.
struct MecanumWheel {
  std::string name;
  Vec3 position = Vec3::Zero();  ///< wheel centre in V
  double radius = 0.0;
  double roller_angle = 0.0;     ///< gamma_i of eqs. 2.26-2.28
  Inertia inertia;               ///< about the wheel centre frame (axes of V); mass 0 if unknown
};

struct Model {
  static constexpr int kBaseDofs = 3;  ///< x_v, y_v, phi_v
  static constexpr int kChassisBody = 2;

  std::string name;
  std::string source;  ///< where it was loaded from (for messages)
  int nv = 0;          ///< number of joints == number of bodies
  int n_base = kBaseDofs;  ///< 3 for a mobile manipulator, 0 for a fixed-base arm (armOnly())

  std::vector<std::string> joint_names;
  std::vector<std::string> body_names;
  std::vector<int> parent;                 ///< parent body, -1 for the world S
  std::vector<SE3> joint_placement;        ///< ^parent_joint T at q = 0
  std::vector<JointType> joint_type;
  std::vector<Vec3> joint_axis;            ///< unit axis in the body (joint) frame
  std::vector<Inertia> body_inertia;       ///< in the body frame
  std::vector<JointLimits> limits;

  std::vector<Frame> frames;
  Vec3 gravity = Vec3(0, 0, -9.81);
  double base_height = 0.0;                ///< h of eq. 2.32
  std::vector<MecanumWheel> wheels;
  Eigen::MatrixXd wheel_matrix;            ///< H(0) of eq. 2.30 (n_w x 3), body twist -> wheel speeds
  Eigen::MatrixXd wheel_matrix_pinv;       ///< least-squares inverse (3 x n_w)

  std::vector<PointOfInterest> points_of_interest;  ///< declared in the robot file (safety/)

  int vehicle_frame = -1;   ///< V: the chassis body frame
  int arm_base_frame = -1;  ///< A
  int flange_frame = -1;
  int tool_frame = -1;      ///< E by default

  int armDofs() const { return nv - n_base; }
  /// The body and its ancestors, the body first (parent[i] < i: see check()).
  SupportRange support(int body) const { return {parent.data(), body}; }
  /// Index of a frame by name, or -1.
  int frameId(std::string_view frame_name) const;
  /// Index of a body by name, or -1.
  int bodyId(std::string_view body_name) const;
  /// Names of all frames, comma separated (for error messages).
  std::string frameNames() const;
};

/// Loaded models are shared, read-only, by everything that runs on them
/// (Controller, SafeMotionUnit, Plant, Simulator, engines).
using ModelPtr = std::shared_ptr<const Model>;
inline ModelPtr shareModel(Model model) { return std::make_shared<const Model>(std::move(model)); }
/// *model; throws omniwbc::Error naming `who` for a null pointer.
const Model& modelOf(const ModelPtr& model, const char* who);

}  // namespace omniwbc
