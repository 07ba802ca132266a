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
  set_wide_cells_apart();
}

namespace {
// The thresholds tried for setting cells apart: bin edges of log2(H / cell), 16 bins per octave from
// H = cell (set_wide_cells_apart).
constexpr int per_octave = 16, bins = 12 * per_octave;
constexpr double tests_per_reach = 32;  // measured on the figure scenes and the hot disk at t = 24
}  // namespace

int CellList::bin_of(double h) const {
  return std::min(bins - 1, static_cast<int>(std::floor(std::log2(h / cell_) * per_octave)));
}

void CellList::set_wide_cells_apart() {
  // Setting apart every cell whose largest h exceeds a threshold H_t leaves a box reaching the largest
  // h below it, about (2 h / cell + 2)^2 cells per query; each cell set apart, of largest h H, is
  // reached by the queries within H of it, about pi (H / cell + 1)^2 of the non-empty cells'
  // particles, and costs each of those some block tests on the way down the pyramid. A few cells set
  // apart are cheaper as a plain list, one test each per query: whichever costs less is used. The
  // thresholds tried are bin edges of log2(H / cell), 16 bins per octave from H = cell: one pass over
  // the cells, no sort.
  const WideBins wide = bin_wide_cells();
  const WideSplit split = choose_wide_split(wide);
  h_box_ = bin_box_[split.bin];
  any_wide_ = split.bin < bins && h_box_ < bin_box_[bins];
  pyramid_ = any_wide_ && split.pyramid;
  wide_list_.clear();
  if (!any_wide_) return;
  for (std::size_t c = 0; c + 1 < start_.size(); ++c)
    if (start_[c] < start_[c + 1] && hmax_[c] > cell_ && bin_of(hmax_[c]) >= split.bin) wide_list_.push_back(c);
  if (pyramid_) build_wide_pyramid();
}

CellList::WideBins CellList::bin_wide_cells() {
  bin_max_.assign(bins, 0.0);
  bin_reach_.assign(bins, 0.0);
  bin_count_.assign(bins, 0);
  WideBins w;
  for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
    if (start_[c] == start_[c + 1]) continue;
    ++w.nonempty;
    const double h = hmax_[c];
    if (h <= cell_) {
      w.below = std::max(w.below, h);
      continue;
    }
    const int b = bin_of(h);
    bin_max_[b] = std::max(bin_max_[b], h);
    bin_reach_[b] += (h / cell_ + 1) * (h / cell_ + 1);
    ++bin_count_[b];
  }
  return w;
}

CellList::WideSplit CellList::choose_wide_split(const WideBins& wide) {
  const auto box_cells = [&](double h) { return (2 * h / cell_ + 2) * (2 * h / cell_ + 2); };
  // Threshold bin t: bins t and above are set apart; t = bins sets nothing apart.
  std::vector<double>& box_reach = bin_box_;  // the largest h of bins below t
  box_reach.assign(bins + 1, wide.below);
  for (int t = 1; t <= bins; ++t) box_reach[t] = std::max(box_reach[t - 1], bin_max_[t - 1]);
  WideSplit best{bins, false};
  double reached = 0, listed = 0, best_cost = box_cells(box_reach[bins]);
  for (int t = bins - 1; t >= 0; --t) {
    reached += tests_per_reach * 3.141592653589793 * bin_reach_[t] / std::max(wide.nonempty, 1.0);
    listed += static_cast<double>(bin_count_[t]);
    const double cost = box_cells(box_reach[t]) + std::min(reached, listed);
    if (cost < best_cost) {
      best = {t, reached < listed};
      best_cost = cost;
    }
  }
  return best;
}

void CellList::build_wide_pyramid() {
  level_nx_.assign(1, nx_);
  level_ny_.assign(1, ny_);
  while (level_nx_.back() > 1 || level_ny_.back() > 1) {
    level_nx_.push_back((level_nx_.back() + 1) / 2);
    level_ny_.push_back((level_ny_.back() + 1) / 2);
  }
  wide_hmax_.resize(level_nx_.size());
  wide_hmax_[0].assign(static_cast<std::size_t>(nx_) * ny_, 0.0);
  for (std::size_t c : wide_list_) wide_hmax_[0][c] = hmax_[c];
  for (std::size_t l = 1; l < level_nx_.size(); ++l) {
    const int bx = level_nx_[l - 1], by = level_ny_[l - 1];
    wide_hmax_[l].assign(static_cast<std::size_t>(level_nx_[l]) * level_ny_[l], 0.0);
    for (int j = 0; j < by; ++j)
      for (int i = 0; i < bx; ++i) {
        double& up = wide_hmax_[l][static_cast<std::size_t>(j / 2) * level_nx_[l] + i / 2];
        up = std::max(up, wide_hmax_[l - 1][static_cast<std::size_t>(j) * bx + i]);
      }
  }
}

void CellList::collect_wide(int level, int i, int j, double xi, double yi, double radius,
                            std::vector<std::size_t>& out) const {
  const double h = wide_hmax_[level][static_cast<std::size_t>(j) * level_nx_[level] + i];
  if (h == 0) return;  // no cell set apart in this block
  // The block covers cells [i 2^level, (i + 1) 2^level) x [j 2^level, (j + 1) 2^level), clipped.
  const double side = cell_ * static_cast<double>(1 << level);
  const double xlo = x0_ + i * side, xhi = std::min(xlo + side, x0_ + nx_ * cell_);
  const double ylo = y0_ + j * side, yhi = std::min(ylo + side, y0_ + ny_ * cell_);
  const double dx = std::max({0.0, xlo - xi, xi - xhi}), dy = std::max({0.0, ylo - yi, yi - yhi});
  const double reach = std::max(radius, h);
  if (dx * dx + dy * dy >= reach * reach) return;
  if (level == 0) {
    out.push_back(static_cast<std::size_t>(j) * nx_ + i);
    return;
  }
  for (int cj = 2 * j; cj <= std::min(2 * j + 1, level_ny_[level - 1] - 1); ++cj)
    for (int ci = 2 * i; ci <= std::min(2 * i + 1, level_nx_[level - 1] - 1); ++ci)
      collect_wide(level - 1, ci, cj, xi, yi, radius, out);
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
  // The cells set apart that reach the point, merged in by index: those before c are visited, c
  // itself is left to the box. Per thread, kept: a query allocates nothing once warm.
  const std::size_t* listed_cells = wide_list_.data();
  std::size_t listed = symmetric && !pyramid_ ? wide_list_.size() : 0;
  if (symmetric && pyramid_) {
    thread_local std::vector<std::size_t> found;
    found.clear();
    collect_wide(static_cast<int>(level_nx_.size()) - 1, 0, 0, xi, yi, radius, found);
    std::sort(found.begin(), found.end());
    listed_cells = found.data();
    listed = found.size();
  }
  std::size_t w = 0;
  const auto visit_listed_before = [&](std::size_t c) {
    for (; w < listed && listed_cells[w] < c; ++w) {
      const double dx = gap(x0_ + static_cast<double>(listed_cells[w] % nx_) * cell_, xi);
      const double dy = gap(y0_ + static_cast<double>(listed_cells[w] / nx_) * cell_, yi);
      visit(listed_cells[w], dx * dx + dy * dy);
    }
    if (w < listed && listed_cells[w] == c) ++w;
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
