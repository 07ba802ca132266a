// The polar solver's cells: loading a density (a profile, a grid, a particle deposit, with the log
// grid's inner mass) and reading the result back at points (docs/design.md "The GravitySolver interface").
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/polar_cic.hpp"
#include "diskgrav/polar_solver.hpp"

namespace diskgrav {

Vec2 PolarSolver::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid_.nr), k = static_cast<int>(cell / grid_.nr);
  return {grid_.rc(i) * cos_phi_[k], grid_.rc(i) * sin_phi_[k]};
}

double PolarSolver::cell_area(std::size_t cell) const { return grid_.cell_area(static_cast<int>(cell % grid_.nr)); }

// Sector averages of the field; with the point-mass option also the field's mass inside r0.
void PolarSolver::load_profile(const DensityField& field) {
  const PolarGrid& g = grid_;
  double* s = sigma_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      s[static_cast<std::size_t>(k) * g.nr + i] =
          field.sector_average(g.edge(i), g.edge(i + 1), k * g.hphi(), (k + 1) * g.hphi());
  check_ring_density(sigma_.span(), g.nr);
  central_mass_ = g.is_log() && options_.inner == InnerMass::point_mass
                      ? field.sector_average(0, g.r0, 0, 2 * std::numbers::pi) * std::numbers::pi * g.r0 * g.r0
                      : 0.0;
  finish_load();
}

// A grid of values only: the central mass, if any, is zero.
void PolarSolver::load_grid(std::span<const double> sigma) {
  if (sigma.size() != grid_.cells())
    throw InputError("density has " + std::to_string(sigma.size()) + " values, the polar grid " +
                     std::to_string(grid_.nr) + " x " + std::to_string(grid_.nphi) + " has " +
                     std::to_string(grid_.cells()) + " cells");
  check_ring_density(sigma, grid_.nr);
  std::copy(sigma.begin(), sigma.end(), sigma_.data());
  central_mass_ = 0;
  finish_load();
}

// Serial, in particle order (deterministic). Inside the log grid's hole a particle is dropped or joins
// the central point mass; beyond the outermost target point it is a SolveError.
void PolarSolver::deposit(const ParticleView& p) {
  check_particle_arrays(p);
  std::fill_n(sigma_.data(), sigma_.size(), 0.0);
  central_mass_ = 0;
  double* s = sigma_.data();
  for (std::size_t n = 0; n < p.m.size(); ++n) {
    check_particle_mass(p, n);
    if (polar_inside_hole(grid_, p.x[n], p.y[n])) {
      if (options_.inner == InnerMass::point_mass) central_mass_ += p.m[n];
      continue;
    }
    const auto st = polar_cic_stencil(grid_, p.x[n], p.y[n]);
    if (!st)
      throw SolveError("particle " + std::to_string(n) + " at (" + std::to_string(p.x[n]) + ", " +
                       std::to_string(p.y[n]) + ") deposits mass outside the polar grid (r > r_{nr-1})");
    for (int c = 0; c < 4; ++c)
      s[st->cell[c]] += p.m[n] * st->weight[c] / grid_.cell_area(static_cast<int>(st->cell[c] % grid_.nr));
  }
  finish_load();
}

void PolarSolver::finish_load() {
  double mass = central_mass_;
  for (std::size_t c = 0; c < grid_.cells(); ++c) mass += sigma_.data()[c] * cell_area(c);
  mass_ = mass;
  solved_ = false;
}

// Phi and the Cartesian g at points with the deposit's stencil, each cell's (g_r, g_phi) turned into
// (g_x, g_y) with that cell's angle.
void PolarSolver::interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  const int nr = grid_.nr;
  const RingFields fields{phi_.data(), gr_.data(), gphi_.data(), cos_phi_.data(), sin_phi_.data(), nr};
  const auto stencil_of = [&](double x, double y) { return polar_cic_stencil(grid_, x, y); };
  const std::size_t np = points.size();
  const std::size_t bad = interpolate_ring_fields(stencil_of, fields, points, phi, g, threads_);
  if (bad < np)
    throw InputError("point (" + std::to_string(points[bad].x) + ", " + std::to_string(points[bad].y) +
                     ") lies outside the polar interpolation region (r0 <= r <= r_{nr-1})");
}

}  // namespace diskgrav
