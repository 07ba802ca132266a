// The cylindrical cloud-in-cell pair: the threaded deposit is the serial one bit for bit, weights through
// the axis, the lone particle's self-force, and interpolation back at the cells.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cylindrical_test_util.hpp"
#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"
#include "lone_particle.hpp"

namespace diskgrav {
namespace {
using namespace testing;

constexpr double pi = std::numbers::pi;

// The deposit runs ring by ring on threads (line_buckets.hpp) but must add every cell's charges in
// particle order, as a serial loop does: the loaded sigma bit for bit the serial sums, on 1 and 3
// threads. 3000 particles in random order, a tenth of them inside the axis ring's centre circle,
// whose clouds reach across the axis.
TEST(CylindricalCic, ThreadedDepositIsTheSerialDepositBitForBit) {
  const CylindricalGrid g{12, 16, 1.0 / 12};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(3000), y(3000), m(3000);
  for (std::size_t n = 0; n < m.size(); ++n) {
    const double r = (n % 10 == 0 ? g.rc(0) : g.rc(g.nr - 1)) * u(rng), phi = 2 * pi * u(rng);
    x[n] = r * std::cos(phi);
    y[n] = r * std::sin(phi);
    m[n] = 0.1 + u(rng);
  }
  std::vector<double> serial(static_cast<std::size_t>(g.nr) * g.nphi, 0.0);
  for (std::size_t n = 0; n < m.size(); ++n) {
    const CylindricalStencil s = *cylindrical_cic_stencil(g, x[n], y[n]);
    for (int q = 0; q < 4; ++q) serial[s.cell[q]] += m[n] * s.weight[q] / g.cell_area(static_cast<int>(s.cell[q] % g.nr));
  }
  for (int threads : {1, 3}) {
    auto o = test_options();
    o.threads = threads;
    CylindricalSolver solver(g, o);
    solver.deposit({x, y, m});
    std::size_t differ = 0;
    for (std::size_t c = 0; c < serial.size(); ++c) differ += solver.density()[c] != serial[c];
    EXPECT_EQ(differ, 0u) << threads << " threads";
  }
}

TEST(CylindricalCic, UniformDepositIsUniformIncludingAxisRing) {
  const CylindricalGrid g{16, 32, 1.0 / 16};
  CylindricalSolver solver(g, test_options());
  // Particles uniform in area up to the outermost centre circle: midpoints in r^2 and in phi, the r^2
  // levels aligned with the centre circles where the radial weights have kinks.
  const int levels = 200, per_cell = 4;
  std::vector<double> x, y, m;
  for (int i = -1; i + 1 < g.nr; ++i) {
    const double sa = i < 0 ? 0.0 : g.rc(i) * g.rc(i), sb = g.rc(i + 1) * g.rc(i + 1);
    for (int l = 0; l < levels; ++l) {
      const double r = std::sqrt(sa + (l + 0.5) * (sb - sa) / levels), weight = (sb - sa) / levels;
      for (int a = 0; a < g.nphi * per_cell; ++a) {
        const double phi = (a + 0.5) * g.hphi() / per_cell;
        x.push_back(r * std::cos(phi));
        y.push_back(r * std::sin(phi));
        m.push_back(weight);  // equal area per particle within a level
      }
    }
  }
  double total = 0;
  for (double v : m) total += v;
  const double r_last = g.rc(g.nr - 1), sigma0 = total / (pi * r_last * r_last);
  solver.deposit({x, y, m});
  EXPECT_NEAR(solver.loaded_mass(), total, 1e-9 * total);  // 4e5 terms summed naively
  const auto sigma = solver.density();
  double worst = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i + 1 < g.nr; ++i) worst = std::max(worst, std::abs(sigma[k * g.nr + i] / sigma0 - 1));
  EXPECT_LE(worst, 1e-5);
  // Plain linear radial weights would over-fill the axis ring by 1/12.
  double ring0_linear = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double u = std::hypot(x[n], y[n]) / g.hr - 0.5;
    ring0_linear += m[n] * (u < 0 ? 1.0 : u < 1 ? 1 - u : 0.0);
  }
  EXPECT_NEAR(ring0_linear / (sigma0 * g.nphi * g.cell_area(0)), 13.0 / 12.0, 1e-5);
}

TEST(CylindricalCic, WeightsArePeriodicAndContinuousThroughTheAxis) {
  const CylindricalGrid g{8, 16, 0.1};
  auto interpolate = [&](double x, double y, const std::vector<double>& f) {
    return cylindrical_cic_stencil(g, x, y)->interpolate(f.data());
  };
  std::vector<double> f(g.cells());  // a smooth Cartesian field sampled on the cells: f = 1 + x + 2 y
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      f[k * g.nr + i] = 1 + g.rc(i) * std::cos(g.phic(k)) + 2 * g.rc(i) * std::sin(g.phic(k));
  // Continuous across the axis and across phi = 0.
  EXPECT_NEAR(interpolate(1e-9, 0, f), interpolate(-1e-9, 0, f), 1e-8);
  EXPECT_NEAR(interpolate(0.3, -1e-12, f), interpolate(0.3, 1e-12, f), 1e-10);
  EXPECT_NEAR(interpolate(0, 0, f), 1.0, 1e-12);  // ring 0 at phi and phi + pi average to the centre value
  // Cell centres return cell values; beyond the outermost centre circle there is no stencil.
  EXPECT_NEAR(interpolate(g.rc(3) * std::cos(g.phic(5)), g.rc(3) * std::sin(g.phic(5)), f), f[5 * g.nr + 3], 1e-12);
  EXPECT_FALSE(cylindrical_cic_stencil(g, g.rc(g.nr - 1) + 0.01, 0));
}

TEST(CylindricalSolver, LoneParticleSelfForceBounded) {
  const CylindricalGrid g{32, 64, 1.0 / 32};
  auto o = test_options();
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  // Self-force of a unit mass at radius r, in units of 1 / A(r), the pull of the unit mass at one cell
  // size sqrt(A), A = max(r, r_0) hr hphi the area of the cells there: near the axis the cells are thin
  // wedges (r hphi << hr) and the cloud is resolved in phi but not in r. Far out it is a few per cent of
  // 1 / hr^2.
  double near_axis = 0, far_out = 0;
  for (const double u : {0.3, 0.5, 0.7, 1.3, 2.6, 4.35, 10.2, 12.5})
    for (const double f : {0.1, 0.5, 0.8}) {
      const double r = u * g.hr, angle = (7 + f) * g.hphi();
      const auto p = testing::lone_particle(solver, r * std::cos(angle), r * std::sin(angle));
      EXPECT_NEAR(p.mass, 1.0, 1e-14);
      EXPECT_LT(p.phi, 0);
      const double force = p.force;
      near_axis = std::max(near_axis, force * std::max(r, g.rc(0)) * g.hr * g.hphi());
      if (u >= 10) far_out = std::max(far_out, force * g.hr * g.hr);
    }
  EXPECT_LE(near_axis, 1.0);
  EXPECT_LE(far_out, 0.05);
}

TEST(CylindricalSolver, InterpolationReproducesCellValues) {
  const auto disk = make_disk("clumps");
  const CylindricalGrid g{32, 64, 2.0 / 32};
  auto o = test_options();
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  solver.load_profile(*disk);
  solver.solve();
  solver.solve_accelerations();
  for (std::size_t c : {std::size_t{5}, std::size_t{7 * 32 + 12}, std::size_t{40 * 32 + 30}}) {
    const Vec2 at[] = {solver.cell_centre(c)};
    double phi[1];
    Vec2 acc[1];
    solver.interpolate(at, phi, acc);
    const double k = static_cast<double>(c / g.nr), gr = solver.accel(0)[c], gp = solver.accel(1)[c];
    const double angle = g.phic(static_cast<int>(k));
    EXPECT_NEAR(phi[0], solver.phi()[c], 1e-12 * std::abs(phi[0]));
    EXPECT_NEAR(acc[0].x, gr * std::cos(angle) - gp * std::sin(angle), 1e-10 * std::hypot(gr, gp));
    EXPECT_NEAR(acc[0].y, gr * std::sin(angle) + gp * std::cos(angle), 1e-10 * std::hypot(gr, gp));
  }
  const Vec2 outside[] = {{2.0, 0.0}};
  double phi[1];
  Vec2 acc[1];
  EXPECT_THROW(solver.interpolate(outside, phi, acc), InputError);
}

}  // namespace
}  // namespace diskgrav
