// Cloud-in-cell (bilinear) weights on a cell-centred Cartesian grid (docs/method.md §2: particle masses to the
// grid and forces back with the same kernel, so a particle exerts no force on itself).
#pragma once
#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/grid.hpp"
#include "diskgrav/line_buckets.hpp"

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

// For an interpolation (both Cartesian solvers): the InputError for a point with no stencil.
[[noreturn]] void throw_point_outside(Vec2 point);

// For a deposit: InputError unless the particle arrays x, y, m have one length.
void check_particle_arrays(const ParticleView& p);
// For a deposit on either grid: InputError unless particle n's mass is finite and not negative.
void check_particle_mass(const ParticleView& p, std::size_t n);
// The stencil of particle n, after checking it: InputError for a non-finite or negative mass,
// SolveError when its cloud would reach past the grid.
CicStencil particle_stencil(const CartesianGrid& g, const ParticleView& p, std::size_t n);

// particle_stencil of every particle into out (resized), on `threads` threads, after
// check_particle_arrays; the error, if any, is the first bad particle's, as in a serial loop.
void particle_stencils(const CartesianGrid& g, const ParticleView& p, int threads, std::vector<CicStencil>& out);

// The deposit of both Cartesian solvers, row by row on threads: prepare() makes every particle's
// stencil and groups the particles by their stencil's lower row (line_buckets.hpp); row() then sums
// one row's charges in particle order, so every cell is the serial loop's sum bit for bit on any
// thread count. The buffers are kept: no allocation once sized.
class CicRowDeposit {
 public:
  void prepare(const CartesianGrid& g, const ParticleView& p, int threads) {
    particle_stencils(g, p, threads, stencils_);
    rows_.build(stencils_.size(), g.ny, [&](std::size_t n) { return stencils_[n].j; });
  }
  // Row j of the surface density into out[0 .. nx): each particle's mass / cell area times its weights
  // on the row, from the particles of rows j (lower cells) and j - 1 (upper cells). Call after prepare
  // with the same grid and particles.
  template <class Real>
  void row(const CartesianGrid& g, const ParticleView& p, std::size_t j, Real* out) const {
    std::fill_n(out, g.nx, Real(0));
    const double inv_area = 1 / g.cell_area();
    rows_.for_each_reaching(j, [&](std::size_t n, bool from_below) {
      const CicStencil& s = stencils_[n];
      const double q = p.m[n] * inv_area;
      out[s.i] += q * (from_below ? s.w01() : s.w00());
      out[s.i + 1] += q * (from_below ? s.w11() : s.w10());
    });
  }

 private:
  std::vector<CicStencil> stencils_;  // by particle
  LineBuckets rows_;                   // the particles by row
};

}  // namespace diskgrav
