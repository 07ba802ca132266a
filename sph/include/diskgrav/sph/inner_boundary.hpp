// The inner boundary (sph.inner_boundary = w): the particles placed between the accretion radius r_a
// and r_a + w are held on their initial circular orbits, a rotating wall of particles. They count in
// the density, as neighbours in the hydro forces and in the gravity deposit, so the free particles just
// outside see a full kernel of neighbours where the accretion hole would leave them one-sided (the
// hole's edge seeds the shear disorder that drains a hot disk; results/sph/hot-disk, inner-boundary/).
// What the free disk exerts on the held particles they do not take up: that torque and power are
// integrated (trapezoid over each step, as the kicks are) into the boundary's tally, so that
// L_particles + accreted + lost + boundary stays L0 up to the grid's torques (docs/sph.md).
#pragma once
#include <cstdint>

#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

// d/dt of what the held particles take from the rest: angular momentum and energy.
struct BoundaryRates {
  double lz = 0, energy = 0;
};

// Holds every particle with r < radius on its circle: radius r, phase theta(t) = theta0 + Omega t with
// Omega = v_phi / r from its present velocity (Particles::orbit_*; t = 0 now). Returns their number.
std::int64_t hold_inside(Particles& p, double radius);
bool is_held(const Particles& p, std::size_t i);

// Puts the held particles where their orbits have them at time t: positions and velocities.
void place_held(Particles& p, double t);

// After a force pass: the rates at which the held particles take L and E from the rest, their share
// of the forces, which the rest loses: the torque sum m (x a_y - y a_x) and the power
// sum m (v . a + du/dt|_A), du/dt|_A = u dA/dt / A the entropy part (the adiabatic part of u follows
// sigma for held particles as for any other). Then zeroes their a and dA/dt, so that the kicks
// leave them on their orbits and the force criterion of the time step ignores them.
BoundaryRates take_held_forces(Particles& p, const Hydro& hydro);

// The step's share of the tally: dt (before + after) / 2, the trapezoid of the kicks.
void add_to_tally(Tally& t, const BoundaryRates& before, const BoundaryRates& after, double dt);

}  // namespace diskgrav::sph
