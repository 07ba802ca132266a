// Second-order differences of a potential on a cylindrical grid (see the header).
#include "cylindrical_differences.hpp"

#include <cstddef>

namespace diskgrav {

// g_r is central; in ring 0 its inner neighbour is ring 0 across the axis (phi + pi, at distance 2 hr
// from ring 1) by regularity; at the outer ring it is one-sided with three points.
// g_phi = -(1/r) dPhi/dphi, central and periodic.
void cylindrical_differences(const CylindricalGrid& grid, const double* f, double* gr, double* gphi, int threads) {
  const int nr = grid.nr, nphi = grid.nphi;
  const double hr = grid.hr, hphi = grid.hphi();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int k = 0; k < nphi; ++k) {
    const std::size_t row = static_cast<std::size_t>(k) * nr;
    const std::size_t up = static_cast<std::size_t>((k + 1) % nphi) * nr;
    const std::size_t down = static_cast<std::size_t>((k + nphi - 1) % nphi) * nr;
    const std::size_t across = static_cast<std::size_t>((k + nphi / 2) % nphi) * nr;
    for (int i = 0; i < nr; ++i) {
      const std::size_t c = row + i;
      const double dphi_dr = i == 0        ? f[c + 1] - f[across]
                             : i == nr - 1 ? 3 * f[c] - 4 * f[c - 1] + f[c - 2]
                                           : f[c + 1] - f[c - 1];
      gr[c] = -dphi_dr / (2 * hr);
      gphi[c] = -(f[up + i] - f[down + i]) / (2 * hphi * grid.rc(i));
    }
  }
}

}  // namespace diskgrav
