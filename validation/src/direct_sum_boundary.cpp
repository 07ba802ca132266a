// The direct-sum boundary values and the multipole expansion's truncation error (direct_sum_boundary.hpp).
#include "direct_sum_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace diskgrav::study {

// Phi(x) = -sum_c q_c / |x - w_c| over the cell masses q_c = sigma_c A_c at the cell centres w_c, the
// masses the multipole moments are built from, at every Dirichlet point of the cylinder. Source and
// boundary points share the angles phi_k, so the kernel depends on k - k' only: per (boundary level,
// source ring) one row of nphi kernel values, then a cyclic sum, O(nphi^2 nr (nz + nr)) in all.
DirectSumBoundary::DirectSumBoundary(const CylinderDomain& d, std::span<const double> sigma, int threads)
    : d_(d), side_(static_cast<std::size_t>(d.plane.nphi) * d.nz), top_(d.plane.cells()) {
  const CylindricalGrid& g = d.plane;
  const int nr = g.nr, nphi = g.nphi, nz = d.nz;
  // One boundary row: value at (rb, phi_k, z) for all k, into out[k * stride].
  auto row = [&](double rb, double z, double* out, std::size_t stride, std::vector<double>& kern) {
    for (int k = 0; k < nphi; ++k) out[k * stride] = 0;
    for (int i = 0; i < nr; ++i) {
      const double ri = g.rc(i), area = g.cell_area(i);
      for (int dk = 0; dk < nphi; ++dk)
        kern[dk] = area / std::sqrt(rb * rb + ri * ri - 2 * rb * ri * std::cos(dk * g.hphi()) + z * z);
      const double* s = sigma.data() + i;
      for (int k = 0; k < nphi; ++k) {
        double sum = 0;
        for (int kp = 0; kp < nphi; ++kp) sum += s[static_cast<std::size_t>(kp) * nr] * kern[(k - kp + nphi) % nphi];
        out[k * stride] -= sum;
      }
    }
  };
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> kern(nphi);
#pragma omp for schedule(dynamic, 1)
    for (int n = 0; n < nz + nr; ++n) {
      if (n < nz)
        row(g.radius(), d.zc(n), side_.data() + n, nz, kern);
      else
        row(g.rc(n - nz), d.zmax(), top_.data() + (n - nz), nr, kern);
    }
  }
}

  // The value at a Dirichlet point, as fill_boundary asks for them: (R, phi_k, z_j) or (r_i, phi_k, zmax).
double DirectSumBoundary::operator()(double r, double phi, double z) const {
  const CylindricalGrid& g = d_.plane;
  const long k = std::lround(phi / g.hphi() - 0.5);
  const bool top = z > d_.zmax() - 0.25 * d_.hz;
  const long n = top ? std::lround(r / g.hr - 0.5) : std::lround(z / d_.hz - 0.5);
  const bool on_grid = k >= 0 && k < g.nphi && std::abs(g.phic(static_cast<int>(k)) - phi) < 1e-9 &&
                       (top ? n >= 0 && n < g.nr && std::abs(g.rc(static_cast<int>(n)) - r) < 1e-9 * g.radius()
                            : n >= 0 && n < d_.nz && std::abs(r - g.radius()) < 1e-9 * g.radius());
  if (!on_grid) throw std::logic_error("direct-sum boundary asked for a point that is not a boundary node");
  return top ? top_[static_cast<std::size_t>(k) * g.nr + n] : side_[static_cast<std::size_t>(k) * d_.nz + n];
}

double direct_sum_at(const CylindricalGrid& g, std::span<const double> sigma, double x, double y, double z) {
  double p = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const double dx = x - g.rc(i) * std::cos(g.phic(k)), dy = y - g.rc(i) * std::sin(g.phic(k));
      p -= sigma[static_cast<std::size_t>(k) * g.nr + i] * g.cell_area(i) / std::sqrt(dx * dx + dy * dy + z * z);
    }
  return p;
}

// Max |multipole - direct sum| / max |direct sum| over the side and top faces: the expansion's
// truncation error where it is applied.
double boundary_value_error(const CylinderDomain& d, std::span<const double> sigma, int order,
                            const DirectSumBoundary& exact) {
  MultipoleExpansion e(order);
  e.compute(d, sigma);
  std::vector<double> side(exact.side().size()), top(exact.top().size());
  e.evaluate_boundary(d, side, top);
  double dmax = 0, vmax = 0;
  for (auto [a, b] :
       {std::pair{std::span<const double>(side), exact.side()}, {std::span<const double>(top), exact.top()}})
    for (std::size_t n = 0; n < a.size(); ++n) {
      dmax = std::max(dmax, std::abs(a[n] - b[n]));
      vmax = std::max(vmax, std::abs(b[n]));
    }
  return dmax / vmax;
}

}  // namespace diskgrav::study
