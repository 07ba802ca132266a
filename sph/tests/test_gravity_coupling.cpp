// Gravity at particle positions through deposit -> solve -> interpolate, on both grids: against a direct
// softened particle-particle sum over a Maclaurin disk of particles (50/90/99th percentiles of the
// relative error), and the two-particle force law (radial and tangential error against separation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/solver_factory.hpp"
#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/initial_conditions.hpp"

using namespace diskgrav;
using namespace diskgrav::sph;

namespace {

std::unique_ptr<GravitySolver> cartesian(double cell) {
  CartesianOptions o;
  o.kernel = parse_kernel("paper");
  o.planner = Planner::estimate;
  return std::make_unique<CartesianSolver>(CartesianGrid::square(static_cast<int>(std::lround(8 / cell)), 4.0), o);
}

std::unique_ptr<GravitySolver> cylindrical(double hr, int nphi) {
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.control.method = SolveMethod::direct;  // exact solution of the discrete equations
  return std::make_unique<CylindricalSolver>(CylindricalGrid{static_cast<int>(std::lround(4 / hr)), nphi, hr}, o);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

struct Percentiles {
  double p50, p90, p99;
};

// Self-gravity of a Maclaurin disk of ~6000 particles (M = 0.5, R = 2, no central body) on the grid,
// against sum_j m_j (x_j - x_i) / (|x_j - x_i|^2 + eps^2)^(3/2), eps = the (radial) cell size.
// Errors relative
// to max(|g_i|, median |g|) (self-gravity vanishes at the disk's centre, where a purely local relative
// error would be meaningless).
Percentiles disk_force_errors(std::unique_ptr<GravitySolver> solver, double eps, const char* label) {
  DiskModel disk;
  PlacementReport rep;
  Particles p = place_disk(disk, 6000, 0.1, 3.0, 7, rep);
  GravityCoupling g(std::move(solver), 0.0, 0.0, INFINITY);
  g.add_accelerations(p);
  const std::size_t n = p.size();
  std::vector<double> err(n), ref(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double gx = 0, gy = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d2 = dx * dx + dy * dy + eps * eps;
      const double f = p.m[j] / (d2 * std::sqrt(d2));
      gx += f * dx;
      gy += f * dy;
    }
    err[i] = std::hypot(p.ax[i] - gx, p.ay[i] - gy);
    ref[i] = std::hypot(gx, gy);
  }
  const double median = percentile(ref, 0.5);
  for (std::size_t i = 0; i < n; ++i) err[i] /= std::max(ref[i], median);
  // Where the errors sit: the largest error in radial bands of 0.4.
  double band[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const int k = std::min(4, static_cast<int>(std::hypot(p.x[i], p.y[i]) / 0.4));
    band[k] = std::max(band[k], err[i]);
  }
  std::printf("%s: largest error for r in [0, 0.4) %.3f, [0.4, 0.8) %.3f, [0.8, 1.2) %.3f, [1.2, 1.6) %.3f, "
              "[1.6, 2) %.3f\n", label, band[0], band[1], band[2], band[3], band[4]);
  return {percentile(err, 0.5), percentile(err, 0.9), percentile(err, 0.99)};
}

// g at probes around a unit point mass at `source`, separation d (in units of `cell`) and 16 angles:
// the largest radial error |g_r d^2 - 1| and tangential error |g_t| d^2 over the angles.
std::pair<double, double> two_particle_errors(GravitySolver& solver, Vec2 source, double d) {
  const std::vector<double> x{source.x}, y{source.y}, m{1.0};
  solver.deposit({x, y, m});
  solver.solve();
  solver.solve_accelerations();
  std::vector<Vec2> pts;
  for (int k = 0; k < 16; ++k) {
    const double th = 2 * std::numbers::pi * (k + 0.37) / 16;
    pts.push_back({source.x + d * std::cos(th), source.y + d * std::sin(th)});
  }
  std::vector<double> phi(pts.size());
  std::vector<Vec2> g(pts.size());
  solver.interpolate(pts, phi, g);
  double er = 0, et = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double ux = (pts[k].x - source.x) / d, uy = (pts[k].y - source.y) / d;
    const double gr = g[k].x * ux + g[k].y * uy, gt = -g[k].x * uy + g[k].y * ux;
    er = std::max(er, std::abs(-gr * d * d - 1));
    et = std::max(et, std::abs(gt) * d * d);
  }
  return {er, et};
}

}  // namespace

TEST(ForceAtParticles, CartesianMatchesSoftenedDirectSum) {
  const Percentiles e = disk_force_errors(cartesian(0.032), 0.032, "Cartesian");
  std::printf("Cartesian h = 0.032: relative force error p50 %.4f p90 %.4f p99 %.4f\n", e.p50, e.p90, e.p99);
  // Measured 0.036 / 0.073 / 0.124: below a cell the CIC cloud and the Plummer softening differ, and
  // 6000 particles put ~1 particle per cell, so particle noise sets these numbers.
  EXPECT_LT(e.p50, 0.05);
  EXPECT_LT(e.p90, 0.10);
  EXPECT_LT(e.p99, 0.18);
}

TEST(ForceAtParticles, CylindricalMatchesSoftenedDirectSum) {
  const Percentiles e = disk_force_errors(cylindrical(0.04, 128), 0.04, "Cylindrical");
  std::printf("Cylindrical hr = 0.04, nphi = 128: relative force error p50 %.4f p90 %.4f p99 %.4f\n", e.p50, e.p90,
              e.p99);
  // Measured 0.046 / 0.143 / 1.16. The polar grid's cells shrink to r hphi << hr near the axis, where
  // a particle's cloud is a thin wedge and its (bounded) self-force is large: the worst errors sit at
  // r < 0.4 (printed above); beyond r = 0.8 they fall to the Cartesian grid's level.
  EXPECT_LT(e.p50, 0.07);
  EXPECT_LT(e.p90, 0.2);
  EXPECT_LT(e.p99, 1.6);
}

TEST(TwoParticleForceLaw, CartesianApproachesInverseSquare) {
  const double h = 0.064;
  auto solver = cartesian(h);
  double previous = INFINITY;
  for (double cells : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    const auto [er, et] = two_particle_errors(*solver, {0.3 + 0.013, -0.2 + 0.029}, cells * h);
    std::printf("Cartesian two-particle: d = %4.0f cells: radial %.4f tangential %.4f\n", cells, er, et);
    // The CIC cloud's force law approaches 1/d^2 as its multipole error, ~(h/d)^2.
    if (cells >= 8) {
      EXPECT_LT(er, 0.05) << cells;
      EXPECT_LT(et, 0.02) << cells;
    }
    if (cells >= 2) EXPECT_LT(er, 0.6 * previous) << "radial error must fall with separation";
    previous = er;
  }
}

TEST(TwoParticleForceLaw, CylindricalApproachesInverseSquare) {
  const double hr = 0.05;
  auto solver = cylindrical(hr, 128);
  // At r = 1.5 the azimuthal cell is 1.5 * 2 pi / 128 = 0.074 ~ 1.5 hr: separations in hr.
  for (double cells : {2.0, 4.0, 8.0, 16.0}) {
    const auto [er, et] = two_particle_errors(*solver, {1.5, 0.1}, cells * hr);
    std::printf("Cylindrical two-particle: d = %4.0f hr: radial %.4f tangential %.4f\n", cells, er, et);
    if (cells >= 8) EXPECT_LT(er, 0.1) << cells;
    if (cells >= 16) {
      EXPECT_LT(er, 0.02) << cells;
      EXPECT_LT(et, 0.03) << cells;
    }
  }
}

TEST(GravityCoupling, CentralBodyIsInverseSquareAndRemovalTallies) {
  GravityCoupling g(nullptr, 0.5, 0.1, 3.0);
  Particles p;
  p.resize(3);
  const double xs[] = {0.05, 1.0, 3.5};
  for (int i = 0; i < 3; ++i) {
    p.x[i] = xs[i];
    p.vy[i] = 2.0;
    p.m[i] = 0.25;
    p.id[i] = i;
  }
  g.add_accelerations(p);
  EXPECT_DOUBLE_EQ(p.ax[1], -0.5);
  EXPECT_DOUBLE_EQ(p.phi_central[1], -0.5);
  Tally acc, lost;
  EXPECT_EQ(g.remove(p, acc, lost, [](std::size_t) { return 0.0; }), 2u);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.id[0], 1);
  EXPECT_DOUBLE_EQ(acc.mass, 0.25);
  EXPECT_DOUBLE_EQ(acc.lz, 0.25 * 0.05 * 2.0);
  EXPECT_DOUBLE_EQ(lost.lz, 0.25 * 3.5 * 2.0);
  EXPECT_EQ(lost.count, 1);
}
