// Cell list: build by stable counting sort, queries over the cells a search circle can touch.
#include "diskgrav/sph/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace diskgrav::sph {

void CellList::build(std::span<const double> x, std::span<const double> y, std::span<const double> h,
                     double cell) {
  const std::size_t n = x.size();
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  if (n > 0) {
    xmin = xmax = x[0];
    ymin = ymax = y[0];
  }
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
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
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = std::min(nx_ - 1, static_cast<int>((x[i] - x0_) / cell_));
    const int cj = std::min(ny_ - 1, static_cast<int>((y[i] - y0_) / cell_));
    cell_of_[i] = static_cast<std::size_t>(cj) * nx_ + ci;
    ++start_[cell_of_[i] + 1];
    hmax_[cell_of_[i]] = std::max(hmax_[cell_of_[i]], h[i]);
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = i;
  xs_.resize(n);
  ys_.resize(n);
  hs_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    xs_[k] = x[order_[k]];
    ys_[k] = y[order_[k]];
    hs_[k] = h[order_[k]];
  }
  list_wide_cells();
}

void CellList::list_wide_cells() {
  // Listing the k widest cells costs k tests per query; the box then reaches the (k+1)-th largest h,
  // about (2 h / cell + 2)^2 cells. Candidates: the 1024 widest non-empty cells.
  constexpr std::size_t max_listed = 1024;
  wide_.clear();
  for (std::size_t c = 0; c + 1 < start_.size(); ++c)
    if (start_[c] < start_[c + 1]) wide_.push_back(c);
  const std::size_t k_max = std::min(max_listed, wide_.size());
  const auto wider = [&](std::size_t a, std::size_t b) { return hmax_[a] > hmax_[b] || (hmax_[a] == hmax_[b] && a < b); };
  std::partial_sort(wide_.begin(), wide_.begin() + std::min(k_max + 1, wide_.size()), wide_.end(), wider);
  const auto h_after = [&](std::size_t k) { return k < wide_.size() ? hmax_[wide_[k]] : 0.0; };
  const auto box_cells = [&](double h) { return (2 * h / cell_ + 2) * (2 * h / cell_ + 2); };
  std::size_t best = 0;
  for (std::size_t k = 1; k <= k_max; ++k)
    if (box_cells(h_after(k)) + k < box_cells(h_after(best)) + best) best = k;
  h_box_ = h_after(best);
  wide_.resize(best);
  std::sort(wide_.begin(), wide_.end());
}

void CellList::query(double xi, double yi, double radius, bool symmetric, std::vector<std::size_t>& out) const {
  if (nx_ == 0) return;
  const double r2 = radius * radius;
  // Appends the members in reach of cell c, at squared distance d2 from the point; a cell is skipped
  // whole when even its largest h cannot reach.
  const auto visit = [&](std::size_t c, double d2) {
    const double cell_reach = symmetric ? std::max(radius, hmax_[c]) : radius;
    if (start_[c] == start_[c + 1] || d2 >= cell_reach * cell_reach) return;
    for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
      const double ddx = xi - xs_[k], ddy = yi - ys_[k], dj2 = ddx * ddx + ddy * ddy;
      if (dj2 < r2 || (symmetric && dj2 < hs_[k] * hs_[k])) out.push_back(order_[k]);
    }
  };
  const auto gap = [&](double lo, double p) { return std::max({0.0, lo - p, p - lo - cell_}); };
  // Listed cells are merged in by index: those before c are visited, c itself is left to the box.
  std::size_t w = 0;
  const std::size_t listed = symmetric ? wide_.size() : 0;
  const auto visit_listed_before = [&](std::size_t c) {
    for (; w < listed && wide_[w] < c; ++w) {
      const double dx = gap(x0_ + static_cast<double>(wide_[w] % nx_) * cell_, xi);
      const double dy = gap(y0_ + static_cast<double>(wide_[w] / nx_) * cell_, yi);
      visit(wide_[w], dx * dx + dy * dy);
    }
    if (w < listed && wide_[w] == c) ++w;
  };
  // The box: radius, or for symmetric queries the largest h of the cells not listed apart.
  const double reach = symmetric ? std::max(radius, h_box_) : radius;
  const int i0 = std::max(0, static_cast<int>(std::floor((xi - reach - x0_) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((xi + reach - x0_) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((yi - reach - y0_) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((yi + reach - y0_) / cell_)));
  for (int cj = j0; cj <= j1; ++cj) {
    const double dy = gap(y0_ + cj * cell_, yi);
    for (int ci = i0; ci <= i1; ++ci) {
      const std::size_t c = static_cast<std::size_t>(cj) * nx_ + ci;
      if (listed) visit_listed_before(c);
      const double dx = gap(x0_ + ci * cell_, xi);
      visit(c, dx * dx + dy * dy);
    }
  }
  visit_listed_before(start_.size());
}

}  // namespace diskgrav::sph
