// Green's function kernels of the Cartesian convolution (docs/method.md §2.2): the value K that multiplies a
// cell's charge q = sigma hx hy in Phi(x0) = -sum q K(x0 - x), and the force kernel D = -grad K in
// g(x0) = -sum q D(x0 - x), for the displacement (i hx, j hy) from source to target cell.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/grid.hpp"
#include "diskgrav/sampling.hpp"

namespace diskgrav {

enum class KernelKind {
  paper,         // 1/r, K(0,0) = 1/(0.5 min(hx, hy)); point samples; first order
  cell_average,  // 1/r, K(0,0) = exact mean of 1/r over the cell; averages
  integrated,    // exact mean of 1/r over the source cell everywhere; averages; second order
  lattice,       // 1/r with the lattice-sum self term; point samples; third order on smooth disks
  softened,      // 1/sqrt(r^2 + eps^2); point samples; reference: Kuzmin seen at height eps
};

struct KernelSpec {
  KernelKind kind = KernelKind::lattice;
  double softening = 0;  // eps, for `softened` only
};

// "paper", "cell-average", "integrated", "lattice", "softened" (parse_kernel in solver_factory.hpp).
std::string_view kernel_name(KernelKind k);
std::vector<std::string> kernel_names();
std::vector<KernelKind> kernel_kinds();  // every kind, in the order of kernel_names()
Sampling kernel_sampling(KernelKind k);

// Self term of the punctured lattice sum that makes sum_{(i,j) != 0} q/r + q K(0,0) third-order
// accurate for smooth densities on an hx x hy lattice:
//   K(0,0) = (2/h1)[ln(4 pi h1/h2) - gamma_E] - (8/h1) sum_{k,n>=1} K0(2 pi k n h2/h1),
// h1 = min(hx, hy), h2 = max(hx, hy) (the sum is symmetric in the axes; this ordering converges fast).
double lattice_self_term(double hx, double hy);

// Mean of 1/r over the rectangle [dx - hx/2, dx + hx/2] x [dy - hy/2, dy + hy/2]: the closed-form
// rectangle integral near the origin, its far-field Taylor series (to fourth order in h) where the
// closed form would lose digits to cancellation.
double mean_inverse_distance(double dx, double dy, double hx, double hy);
// Mean of the force kernel d/|d|^3 over the same rectangle (x and y components).
Vec2 mean_force_kernel(double dx, double dy, double hx, double hy);

class GreenKernel {
 public:
  GreenKernel(KernelSpec spec, double hx, double hy);
  const KernelSpec& spec() const { return spec_; }
  // K for the displacement (i hx, j hy).
  double potential(int i, int j) const;
  // D = -grad K for the displacement (i hx, j hy): (x/r^3, y/r^3) for the point kernels, its cell
  // mean for `integrated`, zero at (0, 0) by symmetry.
  Vec2 force(int i, int j) const;

 private:
  KernelSpec spec_;
  double hx_, hy_, self_;
};

}  // namespace diskgrav
