// Second-order differences of a potential on the log-polar grid (see the header).
#include "polar_differences.hpp"

#include <cmath>
#include <cstddef>

namespace diskgrav {

void log_polar_differences(const PolarGrid& grid, const double* f, double* gr, double* gphi, int threads) {
  const int nr = grid.nr, nphi = grid.nphi;
  const double lnq = std::log(grid.q), hphi = grid.hphi();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int k = 0; k < nphi; ++k) {
    const std::size_t row = static_cast<std::size_t>(k) * nr;
    const std::size_t up = static_cast<std::size_t>((k + 1) % nphi) * nr;
    const std::size_t down = static_cast<std::size_t>((k + nphi - 1) % nphi) * nr;
    for (int i = 0; i < nr; ++i) {
      const std::size_t c = row + i;
      const double dphi_du = i == 0        ? -3 * f[c] + 4 * f[c + 1] - f[c + 2]
                             : i == nr - 1 ? 3 * f[c] - 4 * f[c - 1] + f[c - 2]
                                           : f[c + 1] - f[c - 1];
      const double r = grid.rc(i);
      gr[c] = -dphi_du / (2 * lnq * r);
      gphi[c] = -(f[up + i] - f[down + i]) / (2 * hphi * r);
    }
  }
}

}  // namespace diskgrav
