// Second-order differences of a Cartesian potential (see the header).
#include "diskgrav/cartesian_differences.hpp"

#include <cstddef>

namespace diskgrav {

void difference_rows(const CartesianGrid& g, const double* f, int f_row0, int j_begin, int j_end, double* gx,
                     double* gy, int threads) {
  const int nx = g.nx, ny = g.ny;
  const double ax = -0.5 / g.hx, ay = -0.5 / g.hy;
  const std::size_t up = nx, up2 = 2 * static_cast<std::size_t>(nx);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int j = j_begin; j < j_end; ++j) {
    const double* row = f + static_cast<std::ptrdiff_t>(j - f_row0) * nx;
    double* ox = gx + static_cast<std::size_t>(j - j_begin) * nx;
    double* oy = gy + static_cast<std::size_t>(j - j_begin) * nx;
    for (int i = 0; i < nx; ++i) {
      const double* c = row + i;
      ox[i] = ax * (i == 0        ? -3 * c[0] + 4 * c[1] - c[2]
                    : i == nx - 1 ? 3 * c[0] - 4 * c[-1] + c[-2]
                                  : c[1] - c[-1]);
      oy[i] = ay * (j == 0        ? -3 * c[0] + 4 * c[up] - c[up2]
                    : j == ny - 1 ? 3 * c[0] - 4 * c[-static_cast<std::ptrdiff_t>(up)] + c[-static_cast<std::ptrdiff_t>(up2)]
                                  : c[up] - c[-static_cast<std::ptrdiff_t>(up)]);
    }
  }
}

}  // namespace diskgrav
