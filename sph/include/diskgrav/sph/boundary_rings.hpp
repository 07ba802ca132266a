// The boundary rings. Inner (sph.inner_boundary = w): the particles placed between the accretion radius
// r_a and r_a + w are held at their initial radius, a ring that turns freely but cannot move in or out.
// They count in the density, as neighbours in the hydro forces and in the gravity deposit, so the free
// particles just outside see a full kernel of neighbours where the accretion hole would leave them
// one-sided (the hole's edge seeds the shear disorder that drains a hot disk; results/sph/hot-disk,
// inner-boundary/), and the disk cannot drain into the hole through them. Outer (sph.outer_boundary =
// w): the particles placed beyond the disk radius R - w, held the same way, so the free rim (where
// sigma and T go to zero) cannot spread outwards. With sph.boundary_spin = "free" (the default) the hold
// is a radial constraint: its force is radial, so it exerts no torque about the origin and does no work
// on the tangential motion; angular momentum and energy stay conserved as without it. With "fixed" each
// held particle also keeps its initial angular velocity, as a grid code's inner boundary keeps its
// initial state: the rings can neither be braked nor disordered by the disk next to them, and the
// torque and the work of the forces on them go to the boundary, tallied (RunState::boundary_lz,
// boundary_energy) so that the budgets still close (docs/sph.md).
#pragma once
#include <cstdint>

#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

// Holds every particle with r < radius at its present r (Particles::held_r). Returns their number.
std::int64_t hold_inside(Particles& p, double radius);
// The same for every particle with r > radius (the outer ring).
std::int64_t hold_outside(Particles& p, double radius);
bool is_held(const Particles& p, std::size_t i);

// After a drift, which moves a held particle along a straight line off its circle: back onto the
// circle at its new polar angle, with its angular momentum kept and no radial velocity.
void return_held_to_circles(Particles& p);

// What the constraint took from the forces on the held particles in one force pass: the torque about
// the origin and the power (work per unit time) of the accelerations it removed, times the masses.
struct BoundaryLoad {
  double torque = 0, power = 0;
};

// After a force pass. Free spin: the held particles keep only the tangential part of their
// acceleration (the constraint takes the radial part), so the kicks turn them along their circles; the
// load is then zero to rounding (a radial force, no radial velocity). Fixed spin: they keep none, so
// each turns at its initial angular velocity, and the load is the whole force's.
BoundaryLoad take_constraint_forces(Particles& p, bool fixed_spin);

}  // namespace diskgrav::sph
