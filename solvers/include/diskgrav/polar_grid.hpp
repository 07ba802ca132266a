// The polar solver's in-plane grids (docs/polar-solver.md "Grids"): the cylindrical solver's uniform
// rings (edges i hr, cell centres (i + 1/2) hr), or logarithmic rings (edges r0 q^i) whose cells are
// self-similar. Either way nphi uniform angular cells, laid out a[k*nr + i] like the cylindrical grid.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string_view>

#include "diskgrav/grid.hpp"

namespace diskgrav {

enum class RadialSpacing { uniform, logarithmic };
RadialSpacing parse_radial_spacing(std::string_view name);  // "uniform", "log"; InputError otherwise
std::string_view radial_spacing_name(RadialSpacing s);

struct PolarGrid {
  RadialSpacing spacing = RadialSpacing::uniform;
  int nr = 0, nphi = 0;
  double hr = 0;         // uniform: ring i spans [i hr, (i + 1) hr]
  double r0 = 0, q = 0;  // logarithmic: ring i spans [r0 q^i, r0 q^(i+1)]

  // The cylindrical solver's cells, so that both methods solve the same ones.
  static PolarGrid uniform(const CylindricalGrid& g) { return {RadialSpacing::uniform, g.nr, g.nphi, g.hr, 0, 0}; }
  // nr logarithmic rings from r0 to r1: q = (r1 / r0)^(1 / nr).
  static PolarGrid logarithmic(int nr, int nphi, double r0, double r1) {
    return {RadialSpacing::logarithmic, nr, nphi, 0, r0, std::pow(r1 / r0, 1.0 / nr)};
  }

  bool is_log() const { return spacing == RadialSpacing::logarithmic; }
  // Inner edge of ring i (edge(nr) is the outer radius).
  double edge(int i) const { return is_log() ? r0 * std::pow(q, i) : i * hr; }
  // The target point of ring i, where Phi is computed and g differenced: the uniform ring's centre
  // (i + 1/2) hr, the log ring's geometric centre r0 q^(i + 1/2) (not its area centre): the point
  // that keeps the log cells self-similar, so that the kernel depends on j - i alone.
  double rc(int i) const { return is_log() ? r0 * std::pow(q, i + 0.5) : (i + 0.5) * hr; }
  double hphi() const { return 2.0 * std::numbers::pi / nphi; }
  double phic(int k) const { return (k + 0.5) * hphi(); }
  double inner_radius() const { return edge(0); }
  double radius() const { return edge(nr); }
  std::size_t cells() const { return static_cast<std::size_t>(nr) * static_cast<std::size_t>(nphi); }
  // (edge(i+1)^2 - edge(i)^2) hphi / 2; on the uniform grid r_i hr hphi, as CylindricalGrid's.
  double cell_area(int i) const {
    const double a = edge(i), b = edge(i + 1);
    return 0.5 * (b - a) * (b + a) * hphi();
  }
  // The uniform grid as the cylindrical solver's (InputError for a log grid).
  CylindricalGrid cylindrical() const;

  // InputError naming the problem: nr < 3, nphi < 4 or odd, a non-positive or non-finite hr, r0, or
  // q <= 1.
  void validate() const;
};

// The region the grid serves (docs/design.md "Grids"), as gravity_solver.hpp's for the other grids:
// uniform, the cylinder's R - 2 hr; log, the last ring's inner edge r0 q^(nr-1) (inside its target
// point, beyond which the deposit's stencil would leave the grid).
inline double kept_radius(const PolarGrid& g) { return g.is_log() ? g.edge(g.nr - 1) : g.radius() - 2 * g.hr; }
// The largest side of the cell at (x, y): uniform max(hr, r hphi); log max(r ln q, r hphi), r >= r0.
inline double cell_size(const PolarGrid& g, Vec2 at) {
  const double r = std::hypot(at.x, at.y);
  if (!g.is_log()) return std::max(g.hr, r * g.hphi());
  return std::max(r, g.r0) * std::max(std::log(g.q), g.hphi());
}

}  // namespace diskgrav
