#pragma once
// Assembles and validates a Model. Used by the YAML and URDF readers and by
// programs that build robots in code. Throws omniwbc::Error.
#include <string>

#include "omniwbc/model/model.hpp"

namespace omniwbc {

class ModelBuilder {
 public:
  ModelBuilder(std::string robot_name, std::string source);

  /// Adds the planar base: prismatic x, prismatic y, revolute z about the world
  /// axes, the chassis frame V at height base_height (eq. 2.32). A reader may
  /// instead add the three joints itself; build() checks the structure.
  void addPlanarBase(double base_height, const std::string& chassis_name);

  void setGravity(const Vec3& g) { model_.gravity = g; }
  /// Adds a one-dof joint moving a new body; returns the body index.
  int addJoint(const std::string& joint_name, const std::string& body_name, int parent_body,
               const SE3& placement, JointType type, const Vec3& axis, const JointLimits& limits);
  /// Adds an inertia, given in the body frame, to a body.
  void addInertia(int body, const Inertia& inertia);
  /// Adds a named frame; returns its index.
  int addFrame(const std::string& name, int body, const SE3& placement);
  void addWheel(const MecanumWheel& wheel);
  void setBaseLimits(int base_dof, const JointLimits& limits);
  void setSpecialFrames(const std::string& arm_base, const std::string& flange, const std::string& tool);

  /// Validates and returns the model (precomputes supports and wheel matrices).
  Model build();

 private:
  Model model_;
  std::string arm_base_, flange_, tool_;
};

}  // namespace omniwbc
