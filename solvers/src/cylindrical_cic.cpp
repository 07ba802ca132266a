// Cloud-in-cell stencils on the cylindrical grid.
#include "diskgrav/cylindrical_cic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {

std::optional<CylindricalStencil> cylindrical_cic_stencil(const CylindricalGrid& g, double x, double y) {
  const double r = std::hypot(x, y);
  // A point on the outermost centre circle may land a rounding error outside it: accept 1e-9 cells.
  const double u = r / g.hr - 0.5;
  if (!(u <= g.nr - 1 + 1e-9)) return std::nullopt;  // also NaN
  // Angular position in cells from the centre of cell k = 0, periodic.
  double v = std::atan2(y, x) / g.hphi() - 0.5;
  v -= g.nphi * std::floor(v / g.nphi);
  int k0 = static_cast<int>(v);
  const double fp = v - k0;
  k0 = std::min(k0, g.nphi - 1);
  const int k1 = (k0 + 1) % g.nphi;

  // Radial: inner ring ia with weight 1 - w, outer ring ib with weight w; across the axis both are
  // ring 0, the inner one at the opposite angle.
  int ia, ib, shift = 0;
  double w;
  if (u < 0) {
    ia = ib = 0;
    shift = g.nphi / 2;
    w = u + 1;  // linear from ring 0 at phi + pi (u = -1) to ring 0 at phi (u = 0)
  } else {
    ia = std::min(static_cast<int>(u), g.nr - 2);
    ib = ia + 1;
    w = cylindrical_radial_weight(ia, std::min(u - ia, 1.0));
  }
  auto at = [&](int k, int i) { return static_cast<std::size_t>(k) * g.nr + i; };
  CylindricalStencil s;
  s.cell = {at((k0 + shift) % g.nphi, ia), at((k1 + shift) % g.nphi, ia), at(k0, ib), at(k1, ib)};
  s.weight = {(1 - w) * (1 - fp), (1 - w) * fp, w * (1 - fp), w * fp};
  return s;
}

void cylindrical_particle_stencils(const CylindricalGrid& g, const ParticleView& p, int threads,
                                   std::vector<CylindricalStencil>& out) {
  check_particle_arrays(p);
  const std::size_t n = p.m.size();
  out.resize(n);
  std::size_t bad = n;  // no throwing inside the threads: the first bad particle is reported after
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t k = 0; k < n; ++k) {
    const auto s = std::isfinite(p.m[k]) && p.m[k] >= 0 ? cylindrical_cic_stencil(g, p.x[k], p.y[k]) : std::nullopt;
    if (s)
      out[k] = *s;
    else
      bad = std::min(bad, k);
  }
  if (bad == n) return;
  check_particle_mass(p, bad);
  throw SolveError("particle " + std::to_string(bad) + " at (" + std::to_string(p.x[bad]) + ", " +
                   std::to_string(p.y[bad]) + ") deposits mass outside the grid (r > r_{nr-1})");
}

void check_ring_density(std::span<const double> sigma, int nr) {
  for (std::size_t c = 0; c < sigma.size(); ++c)
    if (!std::isfinite(sigma[c]) || sigma[c] < 0)
      throw InputError("density at cell (k=" + std::to_string(c / nr) + ", i=" + std::to_string(c % nr) + ") is " +
                       std::to_string(sigma[c]) + ": must be finite and non-negative");
}

}  // namespace diskgrav
