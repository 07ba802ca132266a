// Initial conditions of the paper's disk (docs/method.md §2-3): a Maclaurin disk sigma0 sqrt(1 - r^2/R^2),
// M_disk = 2 pi sigma0 R^2 / 3, with additive ring bumps amplitude cos^2(pi (r - r_k) / width) for
// |r - r_k| < width / 2, and T proportional to the unperturbed sigma, T(r_T) = T0. An optional inner
// taper sin^2(pi (r - r_a) / (2 w)) over r_a < r < r_a + w (r_a the accretion radius) takes sigma
// smoothly to zero at the accretion hole (a study option: it does not stop the hot disk's inner
// drain, results/sph/hot-disk/README.md). Equal-mass
// particles on rings (one ring per local interparticle spacing, sqrt(m / sigma) apart, each ring's
// count matching the mass of its annulus) with a random phase per ring from a seeded std::mt19937_64.
#pragma once
#include <cstddef>
#include <vector>

#include "diskgrav/sph/particles.hpp"
#include "diskgrav/sph/scene.hpp"

namespace diskgrav::sph {

struct DiskModel {
  double mass = 0.5, radius = 2, amplitude = 0, width = 0.1, temperature = 0.01, temperature_radius = 0.1,
         temperature_exponent = 1, taper_radius = 0.1, taper_width = 0;
  std::vector<double> centres;

  static DiskModel from(const Scene& s);
  double sigma0() const;                      // central density of the unperturbed disk
  double maclaurin(double r) const;           // sigma0 sqrt(1 - r^2/R^2)
  double taper(double r) const;               // the inner taper's factor (1 with taper_width = 0)
  double unperturbed(double r) const { return maclaurin(r) * taper(r); }
  double bump(double r) const;                // the sum of the ring bumps
  double sigma(double r) const { return unperturbed(r) + bump(r); }
  double temperature_at(double r) const;      // T* = p*/sigma = T0 (unperturbed(r) / maclaurin(r_T))^temperature_exponent
};

struct PlacementReport {
  std::size_t rings = 0;
  double mass_placed = 0;        // mass on particles (r >= inner radius)
  double mass_not_placed = 0;    // the disk's mass inside the inner (accretion) radius
};

// Particle i moves on a circle about the origin: velocity v_phi counter-clockwise, no radial part.
void set_circular_velocity(Particles& p, std::size_t i, double v_phi);

// v_phi(r) of a disk whose particles sit on rings: each ring's mean v_phi, linear between ring radii
// (constant beyond the first and last ring).
class RotationCurve {
 public:
  explicit RotationCurve(const Particles& p);
  double at(double r) const;
  // Every particle of p moves on its circle with the curve's v_phi at its radius.
  void apply(Particles& p) const;

 private:
  std::vector<double> r_, v_;
};

// One axisymmetric wave of the surface density, delta sigma / sigma = amplitude cos(k (r - centre)) w(r),
// w(r) = cos^2(pi (r - centre) / (2 L)) for |r - centre| < L = extent * wavelength (issue 4, ring growth
// against linear theory).
struct Wave {
  double amplitude = 0, wavelength = 0.5, centre = 1.2, extent = 1;
  static Wave from(const Scene& s);
  // The radial displacement xi(r) = -(amplitude / k) sin(k (r - centre)) w(r): moving each particle by
  // it gives -d xi / dr = amplitude cos(k (r - centre)) w(r) to leading order in 1 / (k r), and moves no
  // mass across the window's edges (xi = 0 there), so the disk's mass profile is kept outside it.
  double displacement(double r) const;
};

// Imposes the wave on a disk in rotational equilibrium: each particle moves radially by xi(r) keeping
// its entropy (an adiabatic compression, p* perturbed by gamma* delta sigma / sigma), and takes the
// unperturbed equilibrium v_phi of its new radius (interpolated between the particle rings) with no
// radial velocity. The perturbation is then not in equilibrium and evolves as the linear mode of
// omega^2 = kappa^2 - 2 pi G sigma |k| F(k) + c^2 k^2 started from delta sigma with zero velocity:
// delta sigma(t) = delta sigma(0) [(1 + kappa^2 / s^2) cosh(s t) - kappa^2 / s^2], s^2 = -omega^2.
// (A wave whose v_phi balanced its own pressure and gravity would be a steady state.)
void impose_wave(Particles& p, const Wave& wave);

// Positions, equal masses, ids and a first guess of h (eta sqrt(m / sigma(r))) for about `count`
// particles between r_inner and the disk radius; other fields zero.
Particles place_disk(const DiskModel& disk, std::size_t count, double r_inner, double eta, unsigned long long seed,
                     PlacementReport& report);

}  // namespace diskgrav::sph
