// Glass relaxation of the ring lattice: jitter within the lattice cells, then damped SPH steps of a
// gamma = 3 gas held on the disk's profile by the balancing external force (glass.hpp).
#include "diskgrav/sph/glass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace diskgrav::sph {

namespace {

// rms of sigma_SPH / sigma_t - 1 over the moving particles (needs a density pass).
double rms_deviation(const Particles& p, const DiskModel& disk, const std::vector<char>& moving) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double target = disk.sigma(std::hypot(p.x[i], p.y[i]));
    if (!moving[i] || target <= 0) continue;
    const double d = p.sigma[i] / target - 1;
    sum += d * d;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// d sigma_t / dr by a central difference (the profile is smooth inside the disk: Maclaurin, cos^2
// bumps, sin^2 taper).
double slope(const DiskModel& disk, double r) {
  const double e = 1e-6 * disk.radius;
  const double a = std::max(r - e, 0.0), b = std::min(r + e, disk.radius);
  return (disk.sigma(b) - disk.sigma(a)) / (b - a);
}

// Moves particle i radially back into [r_min, r_max], dropping its radial velocity if it was outside.
void keep_inside(Particles& p, std::size_t i, double r_min, double r_max) {
  const double r = std::hypot(p.x[i], p.y[i]);
  if (r >= r_min && r <= r_max) return;
  const double ux = p.x[i] / r, uy = p.y[i] / r, rc = std::clamp(r, r_min, r_max);
  const double vr = p.vx[i] * ux + p.vy[i] * uy;
  p.x[i] = rc * ux;
  p.y[i] = rc * uy;
  p.vx[i] -= vr * ux;
  p.vy[i] -= vr * uy;
}

// Particles more than their h inside the disk (beyond r_inner, inside R): those that move.
std::vector<char> moving_particles(const Particles& p, double r_inner, double R) {
  std::vector<char> moving(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    moving[i] = r - r_inner > p.h[i] && R - r > p.h[i];
  }
  return moving;
}

// Jitter: a uniform move of up to half the local spacing sqrt(m / sigma_t) in r and along the ring.
void jitter(Particles& p, const DiskModel& disk, const std::vector<char>& moving, double r_inner,
            unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double du = u(rng), dv = u(rng);  // drawn for every particle: the k-th draw is particle k's
    if (!moving[i]) continue;
    const double r = std::hypot(p.x[i], p.y[i]), phi = std::atan2(p.y[i], p.x[i]);
    const double d = std::sqrt(p.m[i] / disk.sigma(r));
    const double rn = r + d * du, phin = phi + d * dv / r;
    p.x[i] = rn * std::cos(phin);
    p.y[i] = rn * std::sin(phin);
    keep_inside(p, i, r_inner, disk.radius);
  }
}

// One damped step: a = -(1/sigma) grad p (SPH, with viscosity) + 3 K sigma_t dsigma_t/dr r_hat, the
// velocity kept by `damping`. False (nothing moved) when no moving particle has a signal velocity.
bool damped_step(Hydro& hydro, Particles& p, const DiskModel& disk, const std::vector<char>& moving, double K,
                 double r_inner) {
  constexpr double courant = 0.3;  // dt = courant min h / v_sig
  constexpr double damping = 0.8;  // velocity kept per step: about critical for waves of ~10 h
  const std::size_t n = p.size();
  hydro.forces(p);
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    if (moving[i] && p.vsig[i] > 0) dt = std::min(dt, courant * p.h[i] / p.vsig[i]);
  if (!std::isfinite(dt)) return false;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!moving[i]) continue;
    const double r = std::hypot(p.x[i], p.y[i]);
    const double held = 3 * K * disk.sigma(r) * slope(disk, r) / r;  // along (x, y) / r
    p.vx[i] = damping * (p.vx[i] + (p.ax[i] + held * p.x[i]) * dt);
    p.vy[i] = damping * (p.vy[i] + (p.ay[i] + held * p.y[i]) * dt);
    p.x[i] += p.vx[i] * dt;
    p.y[i] += p.vy[i] * dt;
    keep_inside(p, i, r_inner, disk.radius);
  }
  hydro.density(p);
  return true;
}

}  // namespace

GlassReport relax_to_glass(Particles& p, const DiskModel& disk, double r_inner, const HydroParams& params,
                           std::int64_t steps, unsigned long long seed) {
  GlassReport report;
  report.steps = steps;
  const std::size_t n = p.size();
  HydroParams relaxing = params;
  relaxing.gamma = 3;
  relaxing.alpha = 1;
  relaxing.balsara = false;  // full viscosity: it damps the relative motions too
  relaxing.cullen_dehnen = false;
  relaxing.viscosity = true;
  Hydro hydro(relaxing);
  // K: sound speed 1 at the central density; it only sets the relaxation's own time unit.
  const double K = 1 / (3 * disk.sigma0() * disk.sigma0());
  std::fill(p.vx.begin(), p.vx.end(), 0.0);
  std::fill(p.vy.begin(), p.vy.end(), 0.0);
  std::fill(p.entropy.begin(), p.entropy.end(), K);
  hydro.density(p);

  const std::vector<char> moving = moving_particles(p, r_inner, disk.radius);
  const auto count = static_cast<std::size_t>(std::count(moving.begin(), moving.end(), 1));
  report.moving_fraction = n ? static_cast<double>(count) / static_cast<double>(n) : 0.0;
  report.rms_lattice = rms_deviation(p, disk, moving);
  jitter(p, disk, moving, r_inner, seed);
  hydro.density(p);
  report.rms_jittered = rms_deviation(p, disk, moving);
  for (std::int64_t s = 0; s < steps; ++s)
    if (!damped_step(hydro, p, disk, moving, K, r_inner)) break;
  report.rms_glass = rms_deviation(p, disk, moving);
  std::fill(p.vx.begin(), p.vx.end(), 0.0);
  std::fill(p.vy.begin(), p.vy.end(), 0.0);
  return report;
}

}  // namespace diskgrav::sph
