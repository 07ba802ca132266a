// The polar solver's kernels (docs/polar-solver.md "Kernels"): the weight with which one annular source
// cell of unit surface density enters the potential at a target point. The default is the exact
// integral of 1/|x - x'| over the cell (piecewise-constant sigma, second order); the Plummer-softened
// point kernels are the ones polar-grid disk codes use, kept for comparison.
#pragma once
#include <string>
#include <string_view>

namespace diskgrav {

enum class PolarKernel {
  cell,        // the exact cell integral of 1 / |x - x'|
  plummer_rr,  // the cell's mass at its target point, 1 / sqrt(|x - x'|^2 + c^2 r r') (self-similar)
  plummer,     // the same with a constant eps: 1 / sqrt(|x - x'|^2 + eps^2) (uniform grid only)
};
PolarKernel parse_polar_kernel(std::string_view name);  // "cell", "plummer-rr", "plummer"
std::string_view polar_kernel_name(PolarKernel k);

struct PolarKernelSpec {
  PolarKernel kind = PolarKernel::cell;
  double softening = 0;  // plummer_rr: c (eps^2 = c^2 r r'); plummer: eps. Unused by cell.

  // InputError for a non-positive or non-finite softening of a softened kernel.
  void validate() const;
  std::string describe() const;  // "cell", "plummer-rr c=0.05"
};

// The exact integral over the annular sector ra <= r' <= rb, pa <= psi <= pb (pb - pa <= 2 pi) of
//   r' dr' dpsi / |x - x'|,  x = (r, 0), x' = r' (cos psi, sin psi),  r > 0,
// accurate to about 1e-13 relative, also for the singular cell that contains x. The r' integral is
// done in closed form,
//   int r' dr' / d = d + r cos(psi) ln(r' - r cos psi + d),  d = |x - x'|,
// the psi integral by adaptive Gauss-Kronrod, the logarithmic singularity at psi = 0 of a cell with
// ra < r < rb removed by a substitution (quadrature.hpp).
double sector_integral(double r, double ra, double rb, double pa, double pb);

// The kernel's weight of the source cell [ra, rb] x [pa, pb], whose target point is (rs, (pa + pb)/2),
// for the target (r, 0): Phi(x) = -sum over cells of sigma_cell times this weight.
double polar_kernel_weight(const PolarKernelSpec& k, double r, double ra, double rb, double rs, double pa, double pb);

}  // namespace diskgrav
