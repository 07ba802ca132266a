// The direct-sum boundary of the boundary study: the multipole expansion's infinite-order limit on
// the same grid (the cell masses summed at every Dirichlet point), and the expansion's error against it.
#pragma once
#include <span>
#include <vector>

#include "diskgrav/grid.hpp"
#include "diskgrav/multipole_boundary.hpp"

namespace diskgrav::study {

// Phi(x) = -sum_c q_c / |x - w_c| over the cell masses q_c = sigma_c A_c at the cell centres w_c, the
// masses the multipole moments are built from, at every Dirichlet point of the cylinder. Source and
// boundary points share the angles phi_k, so the kernel depends on k - k' only: per (boundary level,
// source ring) one row of nphi kernel values, then a cyclic sum, O(nphi^2 nr (nz + nr)) in all.
class DirectSumBoundary {
 public:
  DirectSumBoundary(const CylinderDomain& d, std::span<const double> sigma, int threads);

  // The value at a Dirichlet point, as fill_boundary asks for them: (R, phi_k, z_j) or (r_i, phi_k, zmax).
  double operator()(double r, double phi, double z) const;
  // Layouts of fill_boundary: side[k*nz + j], top[k*nr + i].
  std::span<const double> side() const { return side_; }
  std::span<const double> top() const { return top_; }

 private:
  CylinderDomain d_;
  std::vector<double> side_, top_;
};

// The same sum at one arbitrary point (for checking the direct-sum boundary against an exact potential).
double direct_sum_at(const CylindricalGrid& g, std::span<const double> sigma, double x, double y, double z);

// Max |multipole - direct sum| / max |direct sum| over the side and top faces: the expansion's
// truncation error where it is applied.
double boundary_value_error(const CylinderDomain& d, std::span<const double> sigma, int order,
                            const DirectSumBoundary& exact);

}  // namespace diskgrav::study
