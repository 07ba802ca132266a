// The boundary rings. Inner (sph.inner_boundary = w): the particles placed between the accretion radius
// r_a and r_a + w are held at their initial radius, a ring that turns freely but cannot move in or out.
// They count in the density, as neighbours in the hydro forces and in the gravity deposit, so the free
// particles just outside see a full kernel of neighbours where the accretion hole would leave them
// one-sided (the hole's edge seeds the shear disorder that drains a hot disk; results/sph/hot-disk,
// inner-boundary/), and the disk cannot drain into the hole through them. Outer (sph.outer_boundary =
// w): the particles placed beyond the disk radius R - w, held the same way, so the free rim (where
// sigma and T go to zero) cannot spread outwards. The hold is a radial constraint: its force is radial,
// so it exerts no torque about the origin and does no work on the tangential motion; angular momentum
// and energy stay conserved as without it (docs/sph.md).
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

// After a force pass: the held particles keep only the tangential part of their acceleration (the
// constraint takes the radial part), so the kicks turn them along their circles.
void drop_radial_forces_of_held(Particles& p);

}  // namespace diskgrav::sph
