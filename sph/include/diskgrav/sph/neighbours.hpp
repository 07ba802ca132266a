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
  // Whether the cells set apart are found through the pyramid (many) rather than a list (a few).
  bool wide_cells_in_pyramid() const { return pyramid_; }

 private:
  // Symmetric queries must visit every cell whose largest h reaches the point. A box as wide as the
  // largest h anywhere costs (2 h_max / cell)^2 cells per query, and particles thrown out to a sparse
  // rim (h tens of times the median) make that hundreds of times the usual box. So the widest cells
  // are set apart, and the box reaches only h_box_. The wide cells sit in a pyramid of 2 x 2 blocks
  // holding each block's largest h: a query descends only into blocks that reach it, so its cost
  // grows with the wide cells that do reach it, not with all of them; a handful of wide cells are
  // tested one by one from a list instead, which is cheaper. build() picks the split that
  // minimises the expected cells a query tests. The wide cells found are merged with the box's in
  // cell-index order, which keeps every query's neighbour order that of a box over all cells.
  void set_wide_cells_apart();
  // Its steps: the non-empty cells' largest h binned by log2(H / cell) (bin_max_, bin_reach_,
  // bin_count_; below: the largest h <= cell, never set apart), the threshold bin of least expected
  // cost (bin_box_: the box's reach for each) and whether the cells set apart go in the pyramid, and
  // the pyramid of the cells set apart.
  struct WideBins {
    double below = 0, nonempty = 0;
  };
  struct WideSplit {
    int bin;
    bool pyramid;
  };
  int bin_of(double h) const;
  WideBins bin_wide_cells();
  WideSplit choose_wide_split(const WideBins& wide);
  void build_wide_pyramid();
  // Appends to out the wide cells of pyramid level `level`, block (i, j), and below, that reach the
  // point (distance < max(radius, their largest h)).
  void collect_wide(int level, int i, int j, double xi, double yi, double radius, std::vector<std::size_t>& out) const;

  double cell_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, order_;  // cell c holds order_[start_[c] .. start_[c+1])
  // x, y and h in the order of order_: a query reads its cells' members contiguously, not scattered
  // over the particle arrays (the search was a third of a step's time, most of it cache misses).
  std::vector<double> xs_, ys_, hs_;
  std::vector<std::size_t> cell_of_, fill_;  // build()'s work arrays, kept so a rebuild allocates nothing
  std::vector<double> hmax_;                // the largest h in each cell
  std::vector<double> bin_max_, bin_reach_, bin_box_;  // build()'s work arrays for choosing the split
  std::vector<std::size_t> bin_count_;
  std::vector<std::size_t> wide_list_;     // the cells set apart, by index (a query's list unless pyramid_)
  // Level 0: each cell's largest h if the cell is set apart, else 0; level l + 1: the largest of level
  // l's 2 x 2 blocks; the last level is a single block. level_nx_[l] x level_ny_[l] blocks each.
  std::vector<std::vector<double>> wide_hmax_;
  std::vector<int> level_nx_, level_ny_;
  double h_box_ = 0;                        // the largest h of any cell not set apart
  bool any_wide_ = false;                   // some cell is set apart
  bool pyramid_ = false;                    // and they are found through the pyramid, not wide_list_
};

}  // namespace diskgrav::sph
