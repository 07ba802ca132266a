// Cell list: build by stable counting sort, queries over the cells a search circle can touch.
#include "diskgrav/sph/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace diskgrav::sph {

void CellList::build(std::span<const double> x, std::span<const double> y, std::span<const double> h,
                     double cell) {
  x_ = x;
  y_ = y;
  h_ = h;
  const std::size_t n = x.size();
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  if (n > 0) {
    xmin = xmax = x[0];
    ymin = ymax = y[0];
  }
  hmax_all_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
    hmax_all_ = std::max(hmax_all_, h[i]);
  }
  cell_ = cell;
  // Cap the cell count at ~4 per particle (a sparse cloud would otherwise allocate a huge grid).
  const double max_cells = 4.0 * static_cast<double>(std::max<std::size_t>(n, 16));
  while (((xmax - xmin) / cell_ + 1) * ((ymax - ymin) / cell_ + 1) > max_cells) cell_ *= 1.5;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>((xmax - xmin) / cell_) + 1;
  ny_ = static_cast<int>((ymax - ymin) / cell_) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  start_.assign(cells + 1, 0);
  hmax_.assign(cells, 0.0);
  std::vector<std::size_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = std::min(nx_ - 1, static_cast<int>((x[i] - x0_) / cell_));
    const int cj = std::min(ny_ - 1, static_cast<int>((y[i] - y0_) / cell_));
    cell_of[i] = static_cast<std::size_t>(cj) * nx_ + ci;
    ++start_[cell_of[i] + 1];
    hmax_[cell_of[i]] = std::max(hmax_[cell_of[i]], h[i]);
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of[i]]++] = i;
}

void CellList::query(double xi, double yi, double radius, bool symmetric, std::vector<std::size_t>& out) const {
  if (nx_ == 0) return;
  // Cells within reach: radius, or for symmetric queries the largest h anywhere (cells are then
  // skipped by their own largest h).
  const double reach = symmetric ? std::max(radius, hmax_all_) : radius;
  const int i0 = std::max(0, static_cast<int>(std::floor((xi - reach - x0_) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((xi + reach - x0_) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((yi - reach - y0_) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((yi + reach - y0_) / cell_)));
  const double r2 = radius * radius;
  for (int cj = j0; cj <= j1; ++cj) {
    const double ylo = y0_ + cj * cell_, dy = std::max({0.0, ylo - yi, yi - ylo - cell_});
    for (int ci = i0; ci <= i1; ++ci) {
      const std::size_t c = static_cast<std::size_t>(cj) * nx_ + ci;
      if (start_[c] == start_[c + 1]) continue;
      const double xlo = x0_ + ci * cell_, dx = std::max({0.0, xlo - xi, xi - xlo - cell_});
      const double cell_reach = symmetric ? std::max(radius, hmax_[c]) : radius;
      if (dx * dx + dy * dy >= cell_reach * cell_reach) continue;
      for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
        const std::size_t j = order_[k];
        const double ddx = xi - x_[j], ddy = yi - y_[j], d2 = ddx * ddx + ddy * ddy;
        if (d2 < r2 || (symmetric && d2 < h_[j] * h_[j])) out.push_back(j);
      }
    }
  }
}

}  // namespace diskgrav::sph
