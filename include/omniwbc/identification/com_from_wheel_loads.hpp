#pragma once
// Mass and centre of mass of a chassis from wheel loads (sections 2.4, 3.2.1,
// 5.1), with three uncertainty propagations. Derivation: docs/identification.md.
//
// Static balance with vertical contact forces F_i acting at points p_i (chassis
// frame) and the weight W at the COM c: sum_i F_i (p_i x u) = W (c x u), where
// u is the world vertical in chassis axes. Hence c lies on the line
// m + lambda u with m = sum_i F_i p_i / W. The level phases (u = e_z) give c_x,
// c_y (eq. 2.56) and the mass (eq. 2.58); each tilted phase (rotated about the
// line of the wheels left on the ground) gives c_z by the moment balance about
// that axis; several tilted phases are combined by least squares.
//
// Where a reaction acts depends on the wheel (WheelContactModel): a round wheel
// on a horizontal support touches it at the lowest point of its rim, which
// moves round the rim as the chassis tilts (for a tilt about a line parallel
// to the axles: straight below the axle, so the reaction's line passes
// through the axle); a fixed contact stays at the same point of the chassis.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace omniwbc {

/// Where each wheel's vertical reaction acts (docs/identification.md).
enum class WheelContactModel {
  /// A round wheel (a thin disc of the wheel's radius about its axle) on a
  /// horizontal support: the reaction acts at the lowest point of the rim, found
  /// for each phase's tilt. The default: mecanum and other wheels on scales.
  RoundWheel,
  /// A contact point fixed in the chassis (a foot, a knife edge, a wheel
  /// clamped in a cradle that tilts with the chassis).
  FixedContact,
};

struct WheelLoadPhase {
  std::string name;
  std::vector<std::vector<double>> readings;  ///< per wheel, the repeated scale readings (kg)
  std::vector<int> raised;                    ///< wheels lifted; empty = level
  double tilt_angle = 0.0;                    ///< rad (from the elevation: asin(elevation / span))
  double elevation = 0.0, span = 0.0;         ///< m, when the tilt is given that way (else 0)
  double elevation_resolution = 0.0;          ///< m
};

struct Fixture {
  std::string name;
  double mass = 0.0;                ///< kg
  std::optional<Eigen::Vector3d> com;  ///< chassis frame, when known
};

struct WheelLoadExperiment {
  std::string source;
  std::vector<std::string> wheel_names;
  /// Where each wheel touches a level support, in the chassis frame (Table 3.1).
  std::vector<Eigen::Vector3d> contacts;
  WheelContactModel contact_model = WheelContactModel::RoundWheel;
  /// RoundWheel: each wheel's radius (m, >= 0), required (one per wheel); the
  /// axle centre is `radius` above the contact, along the wheel plane.
  std::vector<double> radii;
  /// RoundWheel: each wheel's axle direction in the chassis frame (not
  /// vertical); empty = every axle along the chassis y axis.
  std::vector<Eigen::Vector3d> axles;
  std::vector<WheelLoadPhase> phases;
  double scale_resolution = 0.0;          ///< kg
  double scale_deviation = 0.0;           ///< kg, observed deviation of a reading
  std::vector<Fixture> subtract;          ///< fixtures hung on the robot during weighing
  int mc_samples = 20000;
  std::uint64_t mc_seed = 1;
};

struct ComEstimate {
  double raw_mass = 0.0;                        ///< kg, before subtracting fixtures
  Eigen::Vector3d raw_com = Eigen::Vector3d::Zero();
  double mass = 0.0;                            ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  bool com_corrected = true;                    ///< false if a fixture's COM is unknown (com = raw_com)
};

/// The uncertainty of (mass, com x, y, z) by one method.
struct ComUncertainty {
  std::string method;
  Eigen::Vector4d value = Eigen::Vector4d::Zero();  ///< half-width (worst case) or standard deviation
  Eigen::Vector4d low = Eigen::Vector4d::Zero();    ///< Monte Carlo 95 % interval
  Eigen::Vector4d high = Eigen::Vector4d::Zero();
  /// gum: the first-order covariance of (mass, com) (uncorrelated inputs, correlated
  /// outputs); monte_carlo: the samples' covariance; worst_case: zero.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
};

struct ComResult {
  ComEstimate estimate;
  std::vector<ComUncertainty> uncertainty;  ///< worst_case, gum, monte_carlo
};

/// Estimate from the mean readings; throws omniwbc::Error on inconsistent input.
ComEstimate estimateCom(const WheelLoadExperiment& experiment);

/// Estimate and the three propagations (a) worst case, (b) GUM first order, (c) Monte Carlo.
ComResult identifyCom(const WheelLoadExperiment& experiment);


}  // namespace omniwbc
