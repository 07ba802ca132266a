// Particle indices grouped by grid line (a Cartesian row, a cylindrical ring), for deposits on threads.
// A cloud-in-cell cloud spans its lower line l and l + 1, so line l receives charge only from the
// particles of lines l and l - 1. Each line's particles are kept in index order (a stable counting
// sort); merging the two lists by index, one thread per line adds every cell's charges in the particle
// order of a serial loop, so the sums are the serial sums bit for bit on any thread count.
#pragma once
#include <cstddef>
#include <vector>

namespace diskgrav {

class LineBuckets {
 public:
  // Groups particles 0 .. n - 1 by line(k) in [0, lines). The arrays are kept: no allocation once sized.
  template <class Line>
  void build(std::size_t n, std::size_t lines, Line&& line) {
    start_.assign(lines + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++start_[static_cast<std::size_t>(line(k)) + 1];
    for (std::size_t l = 0; l < lines; ++l) start_[l + 1] += start_[l];
    fill_.assign(start_.begin(), start_.end() - 1);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k) order_[fill_[static_cast<std::size_t>(line(k))]++] = k;
  }

  // Calls visit(k, from_below) for every particle k of lines l and l - 1, in index order; from_below:
  // k lies in line l - 1, so line l holds its upper cells.
  template <class Visit>
  void for_each_reaching(std::size_t l, Visit&& visit) const {
    std::size_t a = start_[l], b = l > 0 ? start_[l - 1] : 0;
    const std::size_t a_end = start_[l + 1], b_end = l > 0 ? start_[l] : 0;
    while (a < a_end || b < b_end) {
      const bool from_below = a == a_end || (b < b_end && order_[b] < order_[a]);
      visit(from_below ? order_[b++] : order_[a++], from_below);
    }
  }

 private:
  std::vector<std::size_t> start_, fill_, order_;  // line l holds order_[start_[l] .. start_[l+1])
};

}  // namespace diskgrav
