// The inner boundary: particles held on circular orbits, and the torque and power they absorb.
#include "diskgrav/sph/inner_boundary.hpp"

#include <cmath>

namespace diskgrav::sph {

bool is_held(const Particles& p, std::size_t i) { return p.orbit_r[i] > 0; }

std::int64_t hold_inside(Particles& p, double radius) {
  std::int64_t held = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    if (!(r < radius) || r == 0) continue;
    p.orbit_r[i] = r;
    p.orbit_phase[i] = std::atan2(p.y[i], p.x[i]);
    p.orbit_omega[i] = (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]) / (r * r);
    ++held;
  }
  return held;
}

void place_held(Particles& p, double t) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_held(p, i)) continue;
    const double r = p.orbit_r[i], omega = p.orbit_omega[i];
    const double theta = p.orbit_phase[i] + omega * t;
    const double c = std::cos(theta), s = std::sin(theta);
    p.x[i] = r * c;
    p.y[i] = r * s;
    p.vx[i] = -omega * r * s;
    p.vy[i] = omega * r * c;
  }
}

BoundaryRates take_held_forces(Particles& p, const Hydro& hydro) {
  double lz = 0, energy = 0;
  const std::size_t n = p.size();
#pragma omp parallel for reduction(+ : lz, energy) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_held(p, i)) continue;
    const double m = p.m[i];
    lz += m * (p.x[i] * p.ay[i] - p.y[i] * p.ax[i]);
    energy += m * (p.vx[i] * p.ax[i] + p.vy[i] * p.ay[i] +
                   hydro.specific_energy(p, i) * p.dentropy[i] / p.entropy[i]);
    p.ax[i] = p.ay[i] = p.dentropy[i] = 0;
  }
  return {lz, energy};
}

void add_to_tally(Tally& t, const BoundaryRates& before, const BoundaryRates& after, double dt) {
  t.lz += 0.5 * dt * (before.lz + after.lz);
  t.energy += 0.5 * dt * (before.energy + after.energy);
}

}  // namespace diskgrav::sph
