#pragma once
// Internal: Cholesky factorisation and solves for the small symmetric positive
// definite matrices of a mobile manipulator (n ~ 3..30), with the size a
// template parameter. Eigen's dynamic-size LLT spends most of its time in
// dispatch at this size; the fixed-size loops unroll and vectorise (measured
// 2-3x faster at n = 10). N = Eigen::Dynamic works for any n.
#include <Eigen/Core>
#include <cmath>

namespace omniwbc::detail {

/// L L^T = A in place (left-looking): the lower triangle of A becomes L, and
/// inv[j] = 1 / L(j, j). False (A partly overwritten) unless A is positive definite.
template <int N, typename MatA>
bool choleskyInPlace(MatA& A, int n, double* inv) {
  if constexpr (N != Eigen::Dynamic) n = N;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0)) return false;
    const double l = std::sqrt(d);
    inv[j] = 1.0 / l;
    A(j, j) = l;
    for (int i = j + 1; i < n; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= A(i, k) * A(j, k);
      A(i, j) = s * inv[j];
    }
  }
  return true;
}

/// x <- (L L^T)^-1 x for one vector, with L and inv from choleskyInPlace.
template <int N, typename MatL>
void choleskySolveInPlace(const MatL& L, const double* inv, double* x, int n) {
  if constexpr (N != Eigen::Dynamic) n = N;
  for (int i = 0; i < n; ++i) {  // L y = b
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * x[k];
    x[i] = s * inv[i];
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= L(k, i) * x[k];
    x[i] = s * inv[i];
  }
}

/// Calls f.template operator()<N>() with N = n for the common sizes of a
/// mobile manipulator (a planar base 3, arms of 6 and 7, and those plus the
/// base), else with N = Eigen::Dynamic.
template <typename F>
auto withSmallSize(int n, F&& f) {
  switch (n) {
    case 3: return f.template operator()<3>();
    case 6: return f.template operator()<6>();
    case 7: return f.template operator()<7>();
    case 9: return f.template operator()<9>();
    case 10: return f.template operator()<10>();
    default: return f.template operator()<Eigen::Dynamic>();
  }
}

}  // namespace omniwbc::detail
