// The one interface through which drivers and harnesses use any self-gravity backend (docs/design.md
// "The GravitySolver interface"). A backend owns its cells (in a distributed run: this rank's cells),
// loads a surface density onto them, solves for the disk's in-plane potential Phi (G = 1, Phi < 0 for
// positive mass) and the acceleration g = -grad Phi, and reports each solve.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "diskgrav/density_field.hpp"
#include "diskgrav/grid.hpp"
#include "diskgrav/sampling.hpp"
#include "diskgrav/solve_report.hpp"

namespace diskgrav {

// ---- The region a grid serves (docs/design.md "Grids"), one definition for solvers and the factory. ----
// Radius of the largest disk about the origin that stays one cell inside the Cartesian grid's edge on
// every side (the deposit's stencil of a particle there still fits).
inline double kept_radius(const CartesianGrid& g) {
  return std::min({-g.x0 - g.hx, g.x1() - g.hx, -g.y0 - g.hy, g.y1() - g.hy});
}
// The cylinder's R - 2 hr with R = nr hr: beyond it a particle's stencil would reach the last ring.
inline double kept_radius(const CylindricalGrid& g) { return g.radius() - 2 * g.hr; }
// The largest side of the cell at (x, y): max(hx, hy); on the cylinder max(hr, r hphi).
inline double cell_size(const CartesianGrid& g, Vec2) { return std::max(g.hx, g.hy); }
inline double cell_size(const CylindricalGrid& g, Vec2 at) { return std::max(g.hr, std::hypot(at.x, at.y) * g.hphi()); }

// Particles seen by the deposit: positions and masses, equal lengths.
struct ParticleView {
  std::span<const double> x, y, m;
};

class GravitySolver {
 public:
  virtual ~GravitySolver() = default;

  // Stable readable names: the backend ("cartesian", "cylindrical") and its options
  // ("kernel=lattice accel=kernel"), written into result files and benchmark context.
  virtual std::string_view name() const = 0;
  virtual std::string options() const = 0;
  // Which sampling of sigma the solver's discretisation is built for.
  virtual Sampling sampling() const = 0;
  // Wall seconds of the construction: plans, kernel spectra or line factorisations (not solves).
  virtual double setup_seconds() const = 0;

  // ---- The solver's cells, in the solver's own array layout. ----
  virtual std::size_t cell_count() const = 0;
  virtual Vec2 cell_centre(std::size_t cell) const = 0;  // Cartesian coordinates
  virtual double cell_area(std::size_t cell) const = 0;
  // The solver's own domain, so that no caller derives the grid again: the radius within which
  // particles are kept (kept_radius(grid) above) and the cell size at a point (for Jeans lengths in
  // cells).
  virtual double kept_radius() const = 0;
  virtual double cell_size(Vec2 at) const = 0;

  // ---- Load a surface density; each replaces the previous one. ----
  // Evaluates the field on the solver's cells with the solver's sampling().
  virtual void load_profile(const DensityField& field) = 0;
  // cell_count() values in the solver's layout. Throws InputError on a wrong length, a non-finite or
  // a negative value.
  virtual void load_grid(std::span<const double> sigma) = 0;
  // Cloud-in-cell deposit of particle masses. Throws SolveError if mass would land outside the grid.
  virtual void deposit(const ParticleView& particles) = 0;
  // Total mass of the loaded density.
  virtual double loaded_mass() const = 0;

  // ---- Solve. ----
  // The potential on the cells. Throws SolveError when the result cannot be trusted.
  virtual const SolveReport& solve() = 0;
  // The in-plane accelerations on the cells from the last solve, timed on their own.
  virtual const SolveReport& solve_accelerations() = 0;

  // ---- Read back. ----
  virtual std::span<const double> phi() const = 0;
  // Component 0 and 1 of g on the cells: (gx, gy) on a Cartesian grid, (gr, gphi) on a cylindrical
  // one; accel_name() says which.
  virtual std::span<const double> accel(int component) const = 0;
  virtual std::string_view accel_name(int component) const = 0;
  // Phi and g = (gx, gy) at arbitrary points, interpolated consistently with the deposit so that a
  // particle feels no (Cartesian) or a bounded (cylindrical) self-force. Throws InputError for a point
  // outside the interpolation region.
  virtual void interpolate(std::span<const Vec2> points, std::span<double> phi,
                           std::span<Vec2> g) const = 0;
};

}  // namespace diskgrav
