// Cloud-in-cell weights on the cylindrical grid (r, phi): density-conserving radial weights, so a
// uniform particle distribution deposits a uniform sigma in every ring including the one at the axis,
// linear weights in phi, periodic. Deposit and interpolation use the same stencil (docs/method.md §2).
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

// Radial weight of ring i + 1 for a point at r = r_i + t hr (0 <= t <= 1), ring i getting 1 - w:
//   w = t + t (1 - t) hr / (4 r_{i+1/2}),  r_{i+1/2} = (i + 1) hr.
// Plain linear weights t hand each interval [r_i, r_{i+1}] of a uniform disk hr^2/24 too little to the
// outer ring; interior rings lose and gain that alike, but ring 0, which also keeps all of r < r_0,
// ends 1/12 (8 %) over-full. The t(1 - t) term moves exactly hr^2/24 outwards per interval (per unit
// angle and sigma), so every ring receives its own area's share.
constexpr double cylindrical_radial_weight(int i, double t) { return t + t * (1 - t) / (4.0 * (i + 1)); }

// The four cells around a point and their weights (summing to 1). Inside the axis ring's centre
// circle, r < r_0, the inner neighbour is ring 0 across the axis (angle phi + pi), so the stencil and
// the fields interpolated with it stay continuous through the axis.
struct CylindricalStencil {
  std::array<std::size_t, 4> cell{};  // indices a[k*nr + i]
  std::array<double, 4> weight{};

  double interpolate(const double* a) const {
    return weight[0] * a[cell[0]] + weight[1] * a[cell[1]] + weight[2] * a[cell[2]] + weight[3] * a[cell[3]];
  }
};

// The stencil of (x, y), or nothing if the point lies beyond the outermost ring's centres
// (r > r_{nr-1}, where its cloud would reach past the grid) or is not finite. nphi must be even.
std::optional<CylindricalStencil> cylindrical_cic_stencil(const CylindricalGrid& g, double x, double y);

// The stencil of every particle into out (resized), on `threads` threads: InputError for a non-finite
// or negative mass, SolveError for mass beyond the grid, naming the first bad particle.
void cylindrical_particle_stencils(const CylindricalGrid& g, const ParticleView& p, int threads,
                                   std::vector<CylindricalStencil>& out);

}  // namespace diskgrav
