// Cloud-in-cell stencils on the polar grids (see the header).
#include "diskgrav/polar_cic.hpp"

#include <algorithm>
#include <cmath>

namespace diskgrav {

bool polar_inside_hole(const PolarGrid& g, double x, double y) { return g.is_log() && std::hypot(x, y) < g.r0; }

std::optional<CylindricalStencil> polar_cic_stencil(const PolarGrid& g, double x, double y) {
  if (!g.is_log()) return cylindrical_cic_stencil(g.cylindrical(), x, y);
  const double r = std::hypot(x, y);
  if (!(r >= g.r0)) return std::nullopt;  // also NaN
  // Radial position in rings from ring 0's target point; accept 1e-9 rings past the outermost one.
  const double u = std::log(r / g.rc(0)) / std::log(g.q);
  if (!(u <= g.nr - 1 + 1e-9)) return std::nullopt;
  double v = std::atan2(y, x) / g.hphi() - 0.5;
  v -= g.nphi * std::floor(v / g.nphi);
  int k0 = static_cast<int>(v);
  const double fp = v - k0;
  k0 = std::min(k0, g.nphi - 1);
  const int k1 = (k0 + 1) % g.nphi;
  const int ia = u < 0 ? 0 : std::min(static_cast<int>(u), g.nr - 2);
  const double w = u < 0 ? 0.0 : std::min(u - ia, 1.0);
  auto at = [&](int k, int i) { return static_cast<std::size_t>(k) * g.nr + i; };
  CylindricalStencil s;
  s.cell = {at(k0, ia), at(k1, ia), at(k0, ia + 1), at(k1, ia + 1)};
  s.weight = {(1 - w) * (1 - fp), (1 - w) * fp, w * (1 - fp), w * fp};
  return s;
}

}  // namespace diskgrav
