#pragma once
// Pieces shared by the two MJCF writers (export_mjcf.cpp: planar base joints;
// export_mjcf_mecanum.cpp: a floating chassis on mecanum wheels with rollers).
#include <ostream>
#include <string>

#include "omniwbc/io/robot_export.hpp"

namespace omniwbc::mjcf {

std::string v3(const Vec3& v);
std::string quat(const Mat3& R);
/// <inertial .../> of a body; a negligible one (1e-9 kg) for a massless body,
/// which MuJoCo refuses on a moving body.
void inertial(std::ostream& out, const std::string& pad, const Inertia& in);
/// <joint .../> of omniwbc body i (hinge or slide, with its range when asked).
void joint(std::ostream& out, const std::string& pad, const Model& m, int i, bool limits);
/// A <site/> for every named frame on body i.
void sites(std::ostream& out, const std::string& pad, const Model& m, int i);
/// Capsules from body i's origin to each child joint (a sphere when they meet):
/// the arm's primitive collision and visual shapes.
void linkShapes(std::ostream& out, const std::string& pad, const Model& m, int i, double radius);
/// Body i and its subtree; shapes > 0 adds linkShapes of that radius.
void bodyTree(std::ostream& out, const Model& m, int i, int depth, bool limits, double shapes);

}  // namespace omniwbc::mjcf
