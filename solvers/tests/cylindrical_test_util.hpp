// Test helpers shared by the cylindrical solver's tests: options, exact and random densities, error
// norms and the direct method's potential as a reference.
#pragma once
#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"

namespace diskgrav::testing {

inline CylindricalOptions test_options() {
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.threads = 2;
  return o;
}

// The exact potential of a disk as the test-only boundary.
inline CylindricalOptions exact_boundary_options(const AnalyticDisk& disk) {
  CylindricalOptions o = test_options();
  o.exact_boundary = [&disk](double r, double phi, double z) {
    return disk.phi3d(r * std::cos(phi), r * std::sin(phi), z);
  };
  return o;
}

// make_disk("kuzmin")'s scale length, from Phi(0) = -M / a.
inline double kuzmin_scale(const AnalyticDisk& kuzmin) { return -kuzmin.mass() / kuzmin.phi(0, 0); }

// Cell averages of a disk on the grid, laid out a[k*nr + i] (what load_profile loads).
inline std::vector<double> cell_averages(const AnalyticDisk& disk, const CylindricalGrid& g) {
  std::vector<double> s(g.cells());
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      s[static_cast<std::size_t>(k) * g.nr + i] =
          disk.sector_average(i * g.hr, (i + 1) * g.hr, k * g.hphi(), (k + 1) * g.hphi());
  return s;
}

struct Errors {
  double max_rel = 0, l2_rel = 0;  // relative to max |exact| and to the area-weighted L2 norm of exact
};

// In-plane Phi on the cells against exact(x, y).
template <class Exact>
inline Errors plane_errors(const CylindricalSolver& s, std::span<const double> field, Exact exact) {
  double emax = 0, vmax = 0, e2 = 0, v2 = 0;
  for (std::size_t c = 0; c < s.cell_count(); ++c) {
    const Vec2 p = s.cell_centre(c);
    const double v = exact(p.x, p.y), d = field[c] - v;
    emax = std::max(emax, std::abs(d));
    vmax = std::max(vmax, std::abs(v));
    e2 += d * d * s.cell_area(c);
    v2 += v * v * s.cell_area(c);
  }
  return {emax / vmax, std::sqrt(e2 / v2)};
}

inline double max_rel_diff(std::span<const double> a, std::span<const double> b) {
  double d = 0, m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    m = std::max(m, std::abs(b[i]));
  }
  return d / m;
}

// A random density on rings i < filled (the rest empty, so the multipole boundary is valid).
inline std::vector<double> random_density(const CylindricalGrid& g, int filled, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> s(g.cells(), 0.0);
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < filled; ++i) s[static_cast<std::size_t>(k) * g.nr + i] = u(rng);
  return s;
}

// The in-plane Phi of sigma by the direct method, from a fresh solver with options o otherwise.
inline std::vector<double> direct_phi(const CylindricalGrid& g, CylindricalOptions o, const std::vector<double>& sigma) {
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  solver.load_grid(sigma);
  solver.solve();
  return {solver.phi().begin(), solver.phi().end()};
}

}  // namespace diskgrav::testing
