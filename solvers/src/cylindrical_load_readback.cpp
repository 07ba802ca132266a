// The cylindrical solver's cells: loading a density (a profile, a grid, a particle deposit) and reading
// the result back at points (docs/design.md "The GravitySolver interface").
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {

Vec2 CylindricalSolver::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid().nr), k = static_cast<int>(cell / grid().nr);
  return {grid().rc(i) * cos_phi_[k], grid().rc(i) * sin_phi_[k]};
}

double CylindricalSolver::cell_area(std::size_t cell) const {
  return grid().cell_area(static_cast<int>(cell % grid().nr));
}

void CylindricalSolver::load_profile(const DensityField& field) {
  const CylindricalGrid& g = grid();
  double* s = sigma_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      s[static_cast<std::size_t>(k) * g.nr + i] =
          field.sector_average(i * g.hr, (i + 1) * g.hr, k * g.hphi(), (k + 1) * g.hphi());
  check_ring_density(sigma_.span(), g.nr);
  finish_load();
}

void CylindricalSolver::load_grid(std::span<const double> sigma) {
  const CylindricalGrid& g = grid();
  if (sigma.size() != g.cells())
    throw InputError("density has " + std::to_string(sigma.size()) + " values, the grid " + std::to_string(g.nr) +
                     " x " + std::to_string(g.nphi) + " has " + std::to_string(g.cells()) + " cells");
  check_ring_density(sigma, g.nr);
  std::copy(sigma.begin(), sigma.end(), sigma_.data());
  finish_load();
}

void CylindricalSolver::deposit(const ParticleView& p) {
  cylindrical_particle_stencils(grid(), p, threads_, stencils_);
  const std::size_t nr = static_cast<std::size_t>(grid().nr), nphi = static_cast<std::size_t>(grid().nphi);
  // By ring on threads, each cell's charges added in particle order (line_buckets.hpp): a cloud spans
  // rings ia and ia + 1 (an axis cloud ring 0 alone), so ring i takes the cells of its own that the
  // particles of rings i and i - 1 hold.
  rings_.build(stencils_.size(), nr, [&](std::size_t n) { return stencils_[n].cell[0] % nr; });
  double* s = sigma_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < nr; ++i) {
    for (std::size_t k = 0; k < nphi; ++k) s[k * nr + i] = 0;
    const double area = grid().cell_area(static_cast<int>(i));
    rings_.for_each_reaching(i, [&](std::size_t n, bool) {
      const CylindricalStencil& st = stencils_[n];
      for (int q = 0; q < 4; ++q)
        if (st.cell[q] % nr == i) s[st.cell[q]] += p.m[n] * st.weight[q] / area;
    });
  }
  finish_load();
}

void CylindricalSolver::finish_load() {
  const CylindricalGrid& g = grid();
  double mass = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) mass += sigma_.data()[static_cast<std::size_t>(k) * g.nr + i] * g.cell_area(i);
  mass_ = mass;
  sources_ready_ = false;
  solved_ = false;
}

std::span<const double> CylindricalSolver::accel(int component) const {
  return component == 0 ? std::span<const double>(gr_) : std::span<const double>(gphi_);
}

// Phi and the Cartesian g at points with the deposit's stencil; each cell's (g_r, g_phi) is turned into
// (g_x, g_y) with that cell's angle, which also keeps the sum right across the axis.
void CylindricalSolver::interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  const int nr = grid().nr;
  const RingFields fields{phi_.data(), gr_.data(), gphi_.data(), cos_phi_.data(), sin_phi_.data(), nr};
  const auto stencil_of = [&](double x, double y) { return cylindrical_cic_stencil(grid(), x, y); };
  const std::size_t np = points.size();
  const std::size_t bad = interpolate_ring_fields(stencil_of, fields, points, phi, g, threads_);
  if (bad < np)
    throw InputError("point (" + std::to_string(points[bad].x) + ", " + std::to_string(points[bad].y) +
                     ") lies outside the interpolation region r <= r_{nr-1}");
}

}  // namespace diskgrav
