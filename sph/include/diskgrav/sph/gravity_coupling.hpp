// Gravity of the SPH particles through the GravitySolver interface only (issue 4): deposit the masses
// with cloud-in-cell, solve, interpolate g back at the particles with the same kernel; the central
// body's -M_c / r is added analytically. The central body is fixed at the origin and no indirect term
// is added, so linear momentum is not conserved; angular momentum about the origin is, up to the grid's
// own torques. Particles inside the accretion radius or beyond the removal radius (cylinder: R - 2 hr;
// Cartesian: one cell inside the grid edge, where the deposit would still fit) are removed and their
// mass, momentum, angular momentum and energy tallied.
#pragma once
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/sph/particles.hpp"
#include "diskgrav/sph/phase_timers.hpp"

namespace diskgrav::sph {

// What left the simulation through one boundary.
struct Tally {
  double mass = 0, px = 0, py = 0, lz = 0, energy = 0;
  long count = 0;
};

class GravityCoupling {
 public:
  // solver may be null: no self-gravity (hydro tests); central_mass may be 0. Particles are kept
  // within the solver's kept_radius() (Cartesian: the square one cell inside the grid edge), without a
  // solver within removal_radius.
  GravityCoupling(std::unique_ptr<GravitySolver> solver, double central_mass, double accretion_radius,
                  double removal_radius = INFINITY);

  GravitySolver* solver() const { return solver_.get(); }
  double central_mass() const { return central_mass_; }
  double accretion_radius() const { return accretion_radius_; }
  double removal_radius() const { return removal_radius_; }
  // Whether a point lies where particles are kept (the removal test of remove()).
  bool inside(double x, double y) const;
  // The solver's cell size at (x, y) (GravitySolver::cell_size); 0 without a grid. For Jeans lengths
  // in cells.
  double cell_size(double x, double y) const;

  // Removes particles inside the accretion radius (into `accreted`) or outside the kept region (into
  // `lost`). specific_energy(i) gives u_i for the energy tally. Returns the number removed. A particle
  // at a non-finite position is no lost particle but a failed run: SolveError naming it.
  template <class SpecificEnergy>
  std::size_t remove(Particles& p, Tally& accreted, Tally& lost, SpecificEnergy&& u);

  // Adds g = g_self + g_central to ax, ay and stores phi_self, phi_central. Returns the solve report.
  // With timers: the wall seconds of gravity-deposit, -solve, -accelerations, -interpolate and
  // -central are added to `run`, the solver's own phases of both solves to `solver`.
  const SolveReport* add_accelerations(Particles& p, PhaseTimers* run = nullptr, PhaseTimers* solver = nullptr);

 private:
  void tally(const Particles& p, std::size_t i, double u, Tally& t) const;

  std::unique_ptr<GravitySolver> solver_;
  double central_mass_, accretion_radius_, removal_radius_;
  std::vector<Vec2> points_, g_;
  std::vector<double> phi_;
};

template <class SpecificEnergy>
std::size_t GravityCoupling::remove(Particles& p, Tally& accreted, Tally& lost, SpecificEnergy&& u) {
  const std::size_t n = p.size();
  std::vector<char> keep(n, 1);
  std::size_t removed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r2 = p.x[i] * p.x[i] + p.y[i] * p.y[i];
    if (!std::isfinite(r2))
      throw SolveError("particle " + std::to_string(i) + " (id " + std::to_string(p.id[i]) + ") is at x = " +
                       std::to_string(p.x[i]) + ", y = " + std::to_string(p.y[i]) + ": the run has failed");
    Tally* t = r2 < accretion_radius_ * accretion_radius_ ? &accreted : (inside(p.x[i], p.y[i]) ? nullptr : &lost);
    if (!t) continue;
    tally(p, i, u(i), *t);
    keep[i] = 0;
    ++removed;
  }
  if (removed) p.compact(keep);
  return removed;
}

}  // namespace diskgrav::sph
