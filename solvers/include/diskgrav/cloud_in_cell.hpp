// Cloud-in-cell (bilinear) weights on a cell-centred Cartesian grid (PAPER.md 2: particle masses to the
// grid and forces back with the same kernel, so a particle exerts no force on itself).
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

// The four cells around a point: lower-left cell (i, j) and the weights of (i, j), (i+1, j),
// (i, j+1), (i+1, j+1) as products of (1 - fx, fx) and (1 - fy, fy).
struct CicStencil {
  int i = 0, j = 0;
  double fx = 0, fy = 0;

  double w00() const { return (1 - fx) * (1 - fy); }
  double w10() const { return fx * (1 - fy); }
  double w01() const { return (1 - fx) * fy; }
  double w11() const { return fx * fy; }
  // Bilinear interpolation of a field laid out a[j*nx + i].
  double interpolate(const double* a, int nx) const {
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    return w00() * a[c] + w10() * a[c + 1] + w01() * a[c + nx] + w11() * a[c + nx + 1];
  }
};

// The stencil of (x, y), or nothing if the point lies outside the rectangle spanned by the outermost
// cell centres (its cloud would reach past the grid).
std::optional<CicStencil> cic_stencil(const CartesianGrid& g, double x, double y);

// For a deposit: InputError unless the particle arrays x, y, m have one length.
void check_particle_arrays(const ParticleView& p);
// The stencil of particle n, after checking it: InputError for a non-finite or negative mass,
// SolveError when its cloud would reach past the grid.
CicStencil particle_stencil(const CartesianGrid& g, const ParticleView& p, std::size_t n);

// The particles' stencils grouped by their lower row j, each row's particles in index order (a stable
// counting sort). Row j of the grid receives mass only from the particles of rows j (weights w00, w10)
// and j - 1 (w01, w11): merging those two lists by index, one thread per row adds every cell's
// contributions in the particle order of a serial deposit, so the sums are the serial sums bit for bit
// on any thread count. The arrays are kept between deposits (no allocation once sized).
class CicRows {
 public:
  // Stencils of all particles, on `threads` threads; particle_stencil's error for the first bad one.
  void build(const CartesianGrid& g, const ParticleView& p, int threads);
  // Calls add(n, s, upper) for every particle n whose cloud reaches row j, in index order; upper: the
  // particle lies in row j - 1 and row j holds its w01, w11 cells.
  template <class Add>
  void for_each_in_row(std::size_t j, Add&& add) const {
    std::size_t a = start_[j], b = j > 0 ? start_[j - 1] : 0;
    const std::size_t a_end = start_[j + 1], b_end = j > 0 ? start_[j] : 0;
    while (a < a_end || b < b_end) {
      const bool upper = a == a_end || (b < b_end && order_[b] < order_[a]);
      const std::size_t n = upper ? order_[b++] : order_[a++];
      add(n, stencil_[n], upper);
    }
  }

 private:
  std::vector<CicStencil> stencil_;
  std::vector<std::size_t> start_, fill_, order_;  // row j holds order_[start_[j] .. start_[j+1])
};

}  // namespace diskgrav
