#pragma once
// Inertial parameters from motion data (the thesis' future work, section 6.1).
// The joint torques are linear in the inertial parameters of any one body:
//   tau = tau_known(q, qd, qdd) + Y(q, qd, qdd) pi,
//   pi = [m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]
// in a parameter frame P fixed on the body (inertia about P's origin, P's axes).
#include <string>
#include <vector>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

using InertialParameters = Eigen::Matrix<double, 10, 1>;

/// pi of an inertia expressed in P (its COM and inertia in P's axes).
InertialParameters toParameters(const Inertia& in_P);
/// The inertia of pi (mass > 0 needed for a COM); no validity check.
Inertia fromParameters(const InertialParameters& pi);

/// Y (nv x 10): the torques of a body's parameters in frame P = body frame * X.
/// Runs the kinematics itself; allocation-free.
Status inertialRegressor(const Model& model, Data& data, int body, const SE3& X, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 10>> Y) noexcept;

/// A finite Fourier series excitation per joint (Swevers' form), inside the
/// joint limits: q, qd, qdd sampled every dt for `duration` seconds.
struct Trajectory {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qd, qdd;
};
Trajectory excitationTrajectory(const Model& model, double duration, double dt, unsigned seed,
                                int harmonics = 5, double base_frequency = 0.1);

/// One logged sample.
struct MotionSample {
  Eigen::VectorXd q, qd, qdd, tau;
};

/// What to identify: a payload rigidly attached at a frame (all 10 parameters),
/// or the chassis in V (the 4 a planar motion excites: m, m c_x, m c_y, Izz).
enum class InertiaTarget { Payload, Base };

struct InertiaEstimate {
  std::vector<std::string> names;  ///< identified parameters
  Eigen::VectorXd value, standard_error;
  double residual_rms = 0.0;       ///< N or Nm
  int samples = 0, rows = 0;
  bool physically_consistent = false;
  std::string consistency;         ///< why not, when not
  Inertia inertia;                 ///< the estimate as an inertia in P (base: only m, c_x, c_y, Izz meaningful)
};

/// Least squares from a log: tau - tau_known = Y pi, with standard errors
/// sigma^2 (Y^T Y)^-1, sigma^2 = RSS / (rows - parameters). For the payload the
/// model is the robot without it; for the base the robot's chassis inertia is
/// replaced by the estimate. Throws omniwbc::Error if the data cannot excite
/// the parameters.
InertiaEstimate identifyInertia(const Model& model, InertiaTarget target, int frame,
                                const std::vector<MotionSample>& log);

}  // namespace omniwbc
