// The boundary rings: particles constrained to circles, free to turn.
#include "diskgrav/sph/boundary_rings.hpp"

#include <cmath>

namespace diskgrav::sph {

bool is_held(const Particles& p, std::size_t i) { return p.held_r[i] > 0; }

namespace {
template <class Beyond>
std::int64_t hold_where(Particles& p, Beyond beyond) {
  std::int64_t held = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    if (!beyond(r) || r == 0) continue;
    p.held_r[i] = r;
    ++held;
  }
  return held;
}
}  // namespace

std::int64_t hold_inside(Particles& p, double radius) {
  return hold_where(p, [radius](double r) { return r < radius; });
}

std::int64_t hold_outside(Particles& p, double radius) {
  return hold_where(p, [radius](double r) { return r > radius; });
}

void return_held_to_circles(Particles& p) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_held(p, i)) continue;
    // The straight drift keeps x v_y - y v_x; the particle goes back along its radius, so the step
    // turns it by atan(v dt / r) in place of v dt / r, a third-order difference.
    const double l = p.x[i] * p.vy[i] - p.y[i] * p.vx[i];
    const double r = std::hypot(p.x[i], p.y[i]), r0 = p.held_r[i];
    const double c = p.x[i] / r, s = p.y[i] / r;
    p.x[i] = r0 * c;
    p.y[i] = r0 * s;
    p.vx[i] = -l / r0 * s;
    p.vy[i] = l / r0 * c;
  }
}

BoundaryLoad take_constraint_forces(Particles& p, bool fixed_spin) {
  const std::size_t n = p.size();
  double torque = 0, power = 0;
#pragma omp parallel for schedule(static) reduction(+ : torque, power)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_held(p, i)) continue;
    const double r = std::hypot(p.x[i], p.y[i]), c = p.x[i] / r, s = p.y[i] / r;
    const double kept = fixed_spin ? 0.0 : -s * p.ax[i] + c * p.ay[i];
    const double dx = p.ax[i] + s * kept, dy = p.ay[i] - c * kept;  // the removed acceleration
    torque += p.m[i] * (p.x[i] * dy - p.y[i] * dx);
    power += p.m[i] * (p.vx[i] * dx + p.vy[i] * dy);
    p.ax[i] = -s * kept;
    p.ay[i] = c * kept;
  }
  return {torque, power};
}

}  // namespace diskgrav::sph
