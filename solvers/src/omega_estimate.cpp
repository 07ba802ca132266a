// Young's optimal omega per harmonic from Sturm bisection (see the header).
#include "omega_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace diskgrav {

namespace {
// Sturm count: eigenvalues below x of the symmetric tridiagonal matrix with diagonal d and squared
// off-diagonals e2 (the number of negative pivots of T - x I).
int eigenvalues_below(const std::vector<double>& d, const std::vector<double>& e2, double x) {
  int count = 0;
  double q = 1;
  for (std::size_t i = 0; i < d.size(); ++i) {
    q = d[i] - x - (i > 0 ? e2[i - 1] / q : 0.0);
    if (q == 0) q = -1e-300;
    if (q < 0) ++count;
  }
  return count;
}

// The k-th smallest eigenvalue (k from 0) in [lo, hi] by bisection on the Sturm count, down to the
// last bit (the midpoint no longer moves).
double tridiagonal_eigenvalue(const std::vector<double>& d, const std::vector<double>& e2, int k, double lo,
                              double hi) {
  for (;;) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) return mid;
    (eigenvalues_below(d, e2, mid) > k ? hi : lo) = mid;
  }
}
}  // namespace

// Young's theory of block SOR for a consistently ordered (block tridiagonal in z) SPD matrix:
// omega_opt = 2 / (1 + sqrt(1 - rho_J^2)), rho_J the spectral radius of the line-Jacobi iteration
// D^-1 (L + U). The operator A = K_m (x) I + C (x) L_z separates: on u (x) w with K_m u = mu C u the
// line-Jacobi iteration acts as (mu + Dz)^-1 E on w, Dz = diag(1, 2, .., 2, 3) and E the unit
// off-diagonals of L_z. Its largest eigenvalue falls as mu grows, so rho_J belongs to the smallest mu.
// Both are eigenvalues of symmetric tridiagonal matrices, found by Sturm bisection: rho_J is exact, not
// an estimate from model problems, and it differs strongly between m = 0 and high m.
OmegaEstimate estimate_omega(const LineCoefficients& k, std::span<const double> kdiag) {
  const int nr = k.nr, nz = k.nz;
  // mu_min: C^-1/2 K_m C^-1/2.
  std::vector<double> d(nr), e2(nr - 1);
  double hi = 0;
  for (int i = 0; i < nr; ++i) {
    d[i] = kdiag[i] / k.c[i];
    if (i + 1 < nr) e2[i] = k.a_out[i] * k.a_out[i] / (k.c[i] * k.c[i + 1]);
  }
  for (int i = 0; i < nr; ++i)
    hi = std::max(hi, d[i] + (i > 0 ? std::sqrt(e2[i - 1]) : 0) + (i + 1 < nr ? std::sqrt(e2[i]) : 0));
  const double mu = tridiagonal_eigenvalue(d, e2, 0, 0.0, hi);
  // rho_J: (mu + Dz)^-1/2 E (mu + Dz)^-1/2, eigenvalues in (-1, 1).
  std::vector<double> dz(nz, 0.0), f2(nz - 1);
  for (int j = 0; j + 1 < nz; ++j) f2[j] = 1 / ((mu + line_kind(j, nz) + 1) * (mu + line_kind(j + 1, nz) + 1));
  OmegaEstimate e;
  e.rho_jacobi = tridiagonal_eigenvalue(dz, f2, nz - 1, 0.0, 1.0);
  e.optimal_omega = 2 / (1 + std::sqrt((1 - e.rho_jacobi) * (1 + e.rho_jacobi)));
  return e;
}

// SOR needs about 1 / -ln(rho) sweeps per decade, rho the spectral radius of the SOR iteration (Young:
// omega - 1 from the optimum on, larger below it, sqrt(rho) = (omega rho_J + sqrt(omega^2 rho_J^2 -
// 4 (omega - 1))) / 2); m = 0 has rho_J nearest 1.
double sor_cost(double omega, double rho_jacobi) {
  const double w = omega, r = rho_jacobi, disc = w * w * r * r - 4 * (w - 1);
  const double root = disc > 0 ? 0.5 * (w * r + std::sqrt(disc)) : 0.0;
  const double rho = std::clamp(disc > 0 ? root * root : w - 1, 1e-12, 1 - 1e-15);
  return 1 + 1 / -std::log(rho);
}

}  // namespace diskgrav
