// Cloud-in-cell stencils on the Cartesian grid.
#include "diskgrav/cloud_in_cell.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

std::optional<CicStencil> cic_stencil(const CartesianGrid& g, double x, double y) {
  // Position in units of cells, measured from the centre of cell (0, 0).
  double u = (x - g.x0) / g.hx - 0.5, v = (y - g.y0) / g.hy - 0.5;
  // A point on the outermost centre line may land a rounding error outside it: accept 1e-9 cells.
  constexpr double slack = 1e-9;
  if (!(u >= -slack && u <= g.nx - 1 + slack && v >= -slack && v <= g.ny - 1 + slack))
    return std::nullopt;  // also NaN
  u = std::clamp(u, 0.0, g.nx - 1.0);
  v = std::clamp(v, 0.0, g.ny - 1.0);
  // On the last centre line use the cell below with weight 1 on the upper neighbour.
  const int i = std::min(static_cast<int>(u), g.nx - 2), j = std::min(static_cast<int>(v), g.ny - 2);
  return CicStencil{i, j, u - i, v - j};
}

void throw_point_outside(Vec2 point) {
  throw InputError("point (" + std::to_string(point.x) + ", " + std::to_string(point.y) +
                   ") lies outside the interpolation region spanned by the outermost cell centres");
}

void check_particle_arrays(const ParticleView& p) {
  if (p.x.size() != p.m.size() || p.y.size() != p.m.size())
    throw InputError("particle arrays x, y, m differ in length");
}

void check_particle_mass(const ParticleView& p, std::size_t n) {
  if (!std::isfinite(p.m[n]) || p.m[n] < 0)
    throw InputError("particle " + std::to_string(n) + " has mass " + std::to_string(p.m[n]));
}

CicStencil particle_stencil(const CartesianGrid& g, const ParticleView& p, std::size_t n) {
  check_particle_mass(p, n);
  const auto s = cic_stencil(g, p.x[n], p.y[n]);
  if (!s)
    throw SolveError("particle " + std::to_string(n) + " at (" + std::to_string(p.x[n]) + ", " +
                     std::to_string(p.y[n]) + ") deposits mass outside the grid");
  return *s;
}

void particle_stencils(const CartesianGrid& g, const ParticleView& p, int threads, std::vector<CicStencil>& out) {
  check_particle_arrays(p);
  const std::size_t n = p.m.size();
  out.resize(n);
  std::size_t bad = n;  // no throwing inside the threads: the first bad particle is found again after
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t k = 0; k < n; ++k) {
    const auto s = cic_stencil(g, p.x[k], p.y[k]);
    if (s && std::isfinite(p.m[k]) && p.m[k] >= 0)
      out[k] = *s;
    else
      bad = std::min(bad, k);
  }
  if (bad < n) particle_stencil(g, p, bad);  // throws
}

}  // namespace diskgrav
