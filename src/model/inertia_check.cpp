#include "omniwbc/model/inertia_check.hpp"

#include <Eigen/Eigenvalues>
#include "omniwbc/core/text.hpp"

#include "omniwbc/core/error.hpp"

namespace omniwbc {

void checkInertia(const Inertia& in, const std::string& where) {
  if (!std::isfinite(in.mass)) throw Error(where, "mass is not finite");
  if (in.mass < 0) throw Error(where, cat("negative mass (", in.mass, " kg)"));
  if (!in.com.allFinite()) throw Error(where, "centre of mass is not finite");
  if (!in.I_com.allFinite()) throw Error(where, "inertia is not finite");
  const double scale = std::max(1e-12, in.I_com.cwiseAbs().maxCoeff());
  if ((in.I_com - in.I_com.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw Error(where, "inertia is not symmetric");
  if (in.mass == 0.0 && in.I_com.isZero(0.0)) return;  // massless body
  const Eigen::SelfAdjointEigenSolver<Mat3> es(in.I_com);
  const Vec3 l = es.eigenvalues();  // ascending
  if (!(l(0) > 0.0))
    throw Error(where, cat("inertia is not positive definite (principal moments ", general(l(0), 6), ", ",
                                   general(l(1), 6), ", ", general(l(2), 6), ")"));
  if (l(0) + l(1) < l(2) * (1.0 - 1e-9))
    throw Error(where, cat("inertia violates the triangle inequality (principal moments ", general(l(0), 6), " + ",
                                   general(l(1), 6), " < ", general(l(2), 6), ")"));
  if (in.mass == 0.0) throw Error(where, "a body with zero mass must have zero inertia");
}

}  // namespace omniwbc
