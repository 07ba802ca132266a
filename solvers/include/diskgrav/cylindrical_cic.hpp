// Cloud-in-cell weights on the cylindrical grid (r, phi): density-conserving radial weights, so a
// uniform particle distribution deposits a uniform sigma in every ring including the one at the axis,
// linear weights in phi, periodic. Deposit and interpolation use the same stencil (docs/method.md §2).
#pragma once
#include <array>
#include <cstddef>
#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

// Radial weight of ring i + 1 for a point at r = r_i + t hr (0 <= t <= 1), ring i getting 1 - w:
//   w = t + t (1 - t) hr / (4 r_{i+1/2}),  r_{i+1/2} = (i + 1) hr.
// Plain linear weights t hand each interval [r_i, r_{i+1}] of a uniform disk hr^2/24 too little to the
// outer ring; interior rings lose and gain that alike, but ring 0, which also keeps all of r < r_0,
// ends 1/12 (8 %) over-full. The t(1 - t) term moves exactly hr^2/24 outwards per interval (per unit
// angle and sigma), so every ring receives its own area's share.
constexpr double cylindrical_radial_weight(int i, double t) { return t + t * (1 - t) / (4.0 * (i + 1)); }

// The four cells around a point and their weights (summing to 1). Inside the axis ring's centre
// circle, r < r_0, the inner neighbour is ring 0 across the axis (angle phi + pi), so the stencil and
// the fields interpolated with it stay continuous through the axis.
struct CylindricalStencil {
  std::array<std::size_t, 4> cell{};  // indices a[k*nr + i]
  std::array<double, 4> weight{};

  double interpolate(const double* a) const {
    return weight[0] * a[cell[0]] + weight[1] * a[cell[1]] + weight[2] * a[cell[2]] + weight[3] * a[cell[3]];
  }
};

// The stencil of (x, y), or nothing if the point lies beyond the outermost ring's centres
// (r > r_{nr-1}, where its cloud would reach past the grid) or is not finite. nphi must be even.
std::optional<CylindricalStencil> cylindrical_cic_stencil(const CylindricalGrid& g, double x, double y);

// The stencil of every particle into out (resized), on `threads` threads: InputError for a non-finite
// or negative mass, SolveError for mass beyond the grid, naming the first bad particle.
void cylindrical_particle_stencils(const CylindricalGrid& g, const ParticleView& p, int threads,
                                   std::vector<CylindricalStencil>& out);

// InputError naming the first cell (k, i) of a density on rings of nr cells that is not finite and
// non-negative (the cylindrical and polar solvers' load check).
void check_ring_density(std::span<const double> sigma, int nr);

// Fields on rings of nr cells (a[k*nr + i]) as the solvers on such grids hold them: Phi, the polar
// components of g, and each angular row's cos and sin.
struct RingFields {
  const double *phi, *gr, *gphi, *cos_phi, *sin_phi;
  int nr;
};

// Phi and the Cartesian g at points with the stencils STENCIL_OF(x, y) gives (the deposit's own, so a
// particle feels no self-force); each cell's (g_r, g_phi) is turned into (g_x, g_y) with that cell's
// angle, which also keeps the sum right across the axis. Returns the index of the first point without a
// stencil (outside the grid), or points.size() when all were interpolated.
template <class StencilOf>
std::size_t interpolate_ring_fields(const StencilOf& stencil_of, const RingFields& f, std::span<const Vec2> points,
                                    std::span<double> phi, std::span<Vec2> g, int threads) {
  const std::size_t np = points.size();
  std::size_t bad = np;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t n = 0; n < np; ++n) {
    const std::optional<CylindricalStencil> s = stencil_of(points[n].x, points[n].y);
    if (!s) {
      bad = std::min(bad, n);
      continue;
    }
    phi[n] = s->interpolate(f.phi);
    Vec2 sum;
    for (int q = 0; q < 4; ++q) {
      const std::size_t c = s->cell[q];
      const std::size_t k = c / static_cast<std::size_t>(f.nr);
      sum.x += s->weight[q] * (f.gr[c] * f.cos_phi[k] - f.gphi[c] * f.sin_phi[k]);
      sum.y += s->weight[q] * (f.gr[c] * f.sin_phi[k] + f.gphi[c] * f.cos_phi[k]);
    }
    g[n] = sum;
  }
  return bad;
}

}  // namespace diskgrav
