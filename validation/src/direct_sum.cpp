// Direct O(N^2) summation over all pairs of cells with the same kernel values as the convolution.
#include "diskgrav/direct_sum.hpp"

#include <cstdlib>

namespace diskgrav {

DirectSum direct_sum(const CartesianGrid& g, const KernelSpec& spec, std::span<const double> sigma) {
  const int nx = g.nx, ny = g.ny;
  const GreenKernel kernel(spec, g.hx, g.hy);
  // Tables over |di| < nx, |dj| < ny: K is even in both axes, D_x odd in x, D_y odd in y.
  std::vector<double> k(static_cast<std::size_t>(nx) * ny), dx(k.size()), dy(k.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t t = static_cast<std::size_t>(j) * nx + i;
      k[t] = kernel.potential(i, j);
      const Vec2 d = kernel.force(i, j);
      dx[t] = d.x;
      dy[t] = d.y;
    }
  DirectSum out{std::vector<double>(g.cells()), std::vector<double>(g.cells()),
                std::vector<double>(g.cells())};
  const double area = g.cell_area();
#pragma omp parallel for schedule(dynamic, 1)
  for (int jp = 0; jp < ny; ++jp)
    for (int ip = 0; ip < nx; ++ip) {
      double phi = 0, gx = 0, gy = 0;
      for (int js = 0; js < ny; ++js)
        for (int is = 0; is < nx; ++is) {
          const int di = ip - is, dj = jp - js;
          const std::size_t t = static_cast<std::size_t>(std::abs(dj)) * nx + std::abs(di);
          const double q = sigma[static_cast<std::size_t>(js) * nx + is] * area;
          phi -= q * k[t];
          gx -= q * (di < 0 ? -dx[t] : dx[t]);
          gy -= q * (dj < 0 ? -dy[t] : dy[t]);
        }
      const std::size_t p = static_cast<std::size_t>(jp) * nx + ip;
      out.phi[p] = phi;
      out.gx[p] = gx;
      out.gy[p] = gy;
    }
  return out;
}

}  // namespace diskgrav
