// Neighbour search by a cell list: particles sorted by cell with a stable counting sort, so that every
// neighbour loop visits its neighbours in the same order on every run and thread count (the sums are
// then bit-reproducible, which restart exactness needs).
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace diskgrav::sph {

class CellList {
 public:
  // Bins the points (x, y) with smoothing lengths h into square cells of side `cell` (> 0), the
  // cell count capped near the particle count by growing the cell.
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> h, double cell);

  // Appends to `out` every j with |r_i - r_j| < radius (the point itself included when it is a
  // particle), or, when `symmetric`, with |r_i - r_j| < max(radius, h_j): the pairs a force loop
  // must see from both sides.
  void query(double xi, double yi, double radius, bool symmetric, std::vector<std::size_t>& out) const;

  double cell() const { return cell_; }
  // How far a symmetric query searches cell by cell: the largest h outside the cells listed apart.
  double symmetric_reach() const { return h_box_; }

 private:
  // Symmetric queries must visit every cell whose largest h reaches the point. A box as wide as the
  // largest h anywhere costs (2 h_max / cell)^2 cells per query, and a few particles thrown out to a
  // sparse rim (h twenty times the median) make that hundreds of times the usual box. So the widest
  // cells are listed apart and tested one by one, and the box reaches only h_box_; build() picks the
  // split that minimises box cells + listed cells. Both are visited in cell-index order, which keeps
  // every query's neighbour order that of a box over all cells.
  void list_wide_cells();

  double cell_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, order_;  // cell c holds order_[start_[c] .. start_[c+1])
  // x, y and h in the order of order_: a query reads its cells' members contiguously, not scattered
  // over the particle arrays (the search was a third of a step's time, most of it cache misses).
  std::vector<double> xs_, ys_, hs_;
  std::vector<std::size_t> cell_of_, fill_;  // build()'s work arrays, kept so a rebuild allocates nothing
  std::vector<double> hmax_;                // the largest h in each cell
  std::vector<std::size_t> wide_;           // cells listed apart, by index
  double h_box_ = 0;                        // the largest h of any cell not listed
};

}  // namespace diskgrav::sph
