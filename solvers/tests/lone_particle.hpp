// Test helper shared by the solver tests: one particle of unit mass deposited alone, solved, and Phi
// and g interpolated back at its own position (the self-force a grid gives a particle).
#pragma once
#include <cmath>

#include "diskgrav/gravity_solver.hpp"

namespace diskgrav::testing {

struct LoneParticle {
  double mass = 0;   // what the deposit put on the grid
  double phi = 0;    // Phi at the particle
  double force = 0;  // |g| at the particle: its self-force
};

inline LoneParticle lone_particle(GravitySolver& solver, double x, double y) {
  const double xs[] = {x}, ys[] = {y}, ms[] = {1.0};
  solver.deposit({xs, ys, ms});
  const double mass = solver.loaded_mass();
  solver.solve();
  solver.solve_accelerations();
  const Vec2 at[] = {{x, y}};
  double phi[1];
  Vec2 g[1];
  solver.interpolate(at, phi, g);
  return {mass, phi[0], std::hypot(g[0].x, g[0].y)};
}

}  // namespace diskgrav::testing
