// Initial conditions of the paper's disk (PAPER.md 2-3): a Maclaurin disk sigma0 sqrt(1 - r^2/R^2),
// M_disk = 2 pi sigma0 R^2 / 3, with additive ring bumps amplitude cos^2(pi (r - r_k) / width) for
// |r - r_k| < width / 2, and T proportional to the unperturbed sigma, T(r_T) = T0. Equal-mass
// particles on rings (one ring per local interparticle spacing, sqrt(m / sigma) apart, each ring's
// count matching the mass of its annulus) with a random phase per ring from a seeded std::mt19937_64.
#pragma once
#include <cstddef>
#include <vector>

#include "diskgrav/sph/particles.hpp"
#include "diskgrav/sph/scene.hpp"

namespace diskgrav::sph {

struct DiskModel {
  double mass = 0.5, radius = 2, amplitude = 0, width = 0.1, temperature = 0.01, temperature_radius = 0.1;
  std::vector<double> centres;

  static DiskModel from(const Scene& s);
  double sigma0() const;                      // central density of the unperturbed disk
  double unperturbed(double r) const;         // Maclaurin sigma
  double bump(double r) const;                // the sum of the ring bumps
  double sigma(double r) const { return unperturbed(r) + bump(r); }
  double temperature_at(double r) const;      // T* = p*/sigma, proportional to unperturbed(r)
};

struct PlacementReport {
  std::size_t rings = 0;
  double mass_placed = 0;        // mass on particles (r >= inner radius)
  double mass_not_placed = 0;    // the disk's mass inside the inner (accretion) radius
};

// Positions, equal masses, ids and a first guess of h (eta sqrt(m / sigma(r))) for about `count`
// particles between r_inner and the disk radius; other fields zero.
Particles place_disk(const DiskModel& disk, std::size_t count, double r_inner, double eta, unsigned long long seed,
                     PlacementReport& report);

}  // namespace diskgrav::sph
