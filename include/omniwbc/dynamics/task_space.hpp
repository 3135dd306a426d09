#pragma once
// Task-space dynamics (eqs. 2.53, 2.80-2.83) for the whole body, the arm alone
// or the base alone:
//   Lambda = (J M^-1 J^T)^-1, J-bar = M^-1 J^T Lambda, N = I - J^T J-bar^T,
//   mu = J-bar^T (C - M J-bar J-dot) J-bar.
// M and J are those of the selection (Table 2.1): the base alone uses
// M_v + M_a,up (arm locked), the arm alone M_a (base held).
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/sub_bodies.hpp"

namespace omniwbc {

struct TaskSpaceOptions {
  /// Robust mode near singularities: eigenvalues e of Lambda^-1 below
  /// `threshold` (units of 1/kg) are damped, 1/e -> e / (e^2 + rho^2) with
  /// rho^2 = damping^2 (1 - (e / threshold)^2). 0 = plain inverse.
  double damping = 0.0;
  double threshold = 1e-3;
  bool with_mu = true;  ///< compute mu (needs data.C and J-dot)
  bool with_jdot = false;  ///< compute J-dot (implied by with_mu), for taskCoriolisProduct
  bool with_nullspace = true;  ///< form N (n x n); without it, use nullspaceProject
};

/// Workspace and results for one selection (allocate once, reuse every cycle).
struct TaskSpace {
  TaskSpace(const Model& model, Bodies bodies);

  Bodies bodies;
  int offset, n;                    ///< selected coordinates: [offset, offset + n)
  Matrix6X J;                       ///< 6 x n Jacobian of the selection, in S
  Matrix6X Jdot;                    ///< 6 x n
  Eigen::MatrixXd Msel;             ///< n x n; after computeTaskSpace its lower triangle holds L, M = L L^T
  Eigen::VectorXd inv_diag;         ///< n: 1 / diag(L)
  Matrix6X JMinv;                   ///< 6 x n: J M^-1 = (M^-1 J^T)^T
  Mat6 Lambda_inv = Mat6::Zero();
  Mat6 Lambda = Mat6::Zero();       ///< eq. 2.53a
  Mat6 mu = Mat6::Zero();           ///< eq. 2.53c
  Eigen::MatrixXd Jbar;             ///< n x 6, eq. 2.53b
  Eigen::MatrixXd N;                ///< n x n null-space projector of eq. 2.81 (with_nullspace)
  bool has_N = false;               ///< N is current (with_nullspace was set)
  Eigen::MatrixXd CJbar;            ///< n x 6 scratch
  Eigen::VectorXd x, y;             ///< n scratch
  Eigen::VectorXd y_full, Cy_full;  ///< nv scratch of taskCoriolisProduct
  /// Conditioning of Lambda^-1. Exact eigenvalue ratio when the eigen-decomposition
  /// ran (robust mode near a singularity, or a failed Cholesky); otherwise the
  /// ratio of the Cholesky pivots, an estimate. Infinite when singular.
  double condition = 0.0;
  /// Smallest eigenvalue of Lambda^-1 (exact as above), or the smallest Cholesky
  /// pivot, which bounds it from above.
  double min_eigenvalue = 0.0;
  bool regularised = false;         ///< damping was applied
};

/// Task-space quantities of the frame. Needs computeAllTerms (M and the spatial
/// velocities), and coriolisMatrix when options.with_mu. Returns Singular
/// (and zero outputs) if Lambda^-1 is singular and damping is off.
/// UnknownIndex for a frame out of range.
Status computeTaskSpace(const Model& model, Data& data, int frame, TaskSpace& ts,
                        const TaskSpaceOptions& options = {}) noexcept;
/// The same with the frame's 6 x nv Jacobian given (e.g. data.J as
/// computeAllTerms left it), so it is not computed again.
Status computeTaskSpace(const Model& model, Data& data, int frame, const Eigen::Ref<const Matrix6X>& J,
                        TaskSpace& ts, const TaskSpaceOptions& options = {}) noexcept;

/// mu v without forming C or mu (eq. 2.53c applied to a vector):
/// mu v = J-bar^T C (J-bar v) - Lambda J-dot (J-bar v), with C y from coriolisProduct.
/// v and out in S axes. Needs computeTaskSpace with with_jdot (or with_mu).
Status taskCoriolisProduct(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, Vec6& out) noexcept;
/// The same, and out2 = C(q, qd) y2 (nv entries) in the same pass (coriolisProduct2).
Status taskCoriolisProduct(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, Vec6& out,
                           const VecRef& y2, Eigen::Ref<Eigen::VectorXd> out2) noexcept;

/// The same product for the joint-space velocity y = J-bar v + y0 (y0: n
/// entries of the selection, e.g. its null-space velocity):
/// out = J-bar^T C y - Lambda J-dot y, in one C y pass; with y2 and out2 (both
/// or neither) also out2 = C(q, qd) y2, and likewise out3 = C(q, qd) y3.
Status taskCoriolisProductWith(const Model& model, Data& data, TaskSpace& ts, const Vec6& v, const VecRef& y0,
                               Vec6& out, const VecRef* y2 = nullptr, Eigen::Ref<Eigen::VectorXd>* out2 = nullptr,
                               const VecRef* y3 = nullptr, Eigen::Ref<Eigen::VectorXd>* out3 = nullptr) noexcept;

/// out = N w = w - J^T (J-bar^T w) (eq. 2.81 applied to a vector, O(6n)); w, out: n entries.
Status nullspaceProject(const TaskSpace& ts, const Eigen::Ref<const Eigen::VectorXd>& w,
                        Eigen::Ref<Eigen::VectorXd> out) noexcept;

/// The Cholesky factor of the selection's block of M into ts.Msel (needs crba or
/// computeAllTerms); Singular if it is not positive definite.
Status factorSelectionInertia(const Model& model, const Data& data, TaskSpace& ts) noexcept;
/// Reflected mass (eq. 2.83) along u (unit, S) of a point whose Jacobian J_point
/// (6 x nv, S, linear rows first) is given, with the factor left in ts.Msel by
/// factorSelectionInertia or computeTaskSpace. Uses ts.x and ts.y as workspace.
Status reflectedMassFactored(TaskSpace& ts, const Eigen::Ref<const Matrix6X>& J_point, const Vec3& u,
                             double& mass) noexcept;

/// Reflected mass along the unit direction u at a point fixed on a body (eq. 2.83):
/// m_u = 1 / (u^T J_tr M^-1 J_tr^T u), with M and J of the selection. Needs
/// forwardKinematics and crba. Writes 0 and returns Singular if undefined
/// (e.g. the selection cannot move the point along u).
Status reflectedMass(const Model& model, Data& data, int body, const Vec3& point, const Vec3& u,
                     TaskSpace& ws, double& mass) noexcept;

}  // namespace omniwbc
