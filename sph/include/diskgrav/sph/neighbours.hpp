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

 private:
  std::span<const double> x_, y_, h_;
  double cell_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, order_;  // cell c holds order_[start_[c] .. start_[c+1])
  std::vector<double> hmax_;                // the largest h in each cell
  double hmax_all_ = 0;
};

}  // namespace diskgrav::sph
