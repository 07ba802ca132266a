// A relaxed-glass start (issue 4: "rings of particles with jittered phases, or a relaxed glass"): the
// ring lattice of place_disk, each particle moved at random within its lattice cell, then relaxed by
// damped SPH dynamics towards the disk's own sigma(r). The relaxing gas has p = K sigma^3 (gamma = 3,
// whose (1 / sigma) dp/dr = 3 K sigma dsigma/dr stays finite at the Maclaurin rim) and feels the
// external acceleration +3 K sigma_t dsigma_t/dr that balances it where the SPH sigma equals the
// target sigma_t(r), so the fixed point is a disordered arrangement with the disk's profile. The
// layers within one support radius of the accretion hole and of the rim keep their lattice places
// (they have no neighbours on one side, and would be pushed into the hole or off the rim).
#pragma once
#include <cstdint>

#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/initial_conditions.hpp"
#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

struct GlassReport {
  std::int64_t steps = 0;
  // rms of sigma_SPH / sigma_t(r) - 1 over the moving particles: on the ring lattice, after the
  // jitter, after the relaxation.
  double rms_lattice = 0, rms_jittered = 0, rms_glass = 0;
  double moving_fraction = 0;  // of the particles, those not in the frozen edge layers
};

// Relaxes p (positions and h of place_disk; the other fields are overwritten and left zero or stale)
// for `steps` damped steps with the kernel and neighbour number of `params`. Deterministic for a seed.
GlassReport relax_to_glass(Particles& p, const DiskModel& disk, double r_inner, const HydroParams& params,
                           std::int64_t steps, unsigned long long seed);

}  // namespace diskgrav::sph
