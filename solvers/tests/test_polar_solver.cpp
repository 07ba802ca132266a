// Polar convolution solver: equality with a direct sum of the same discrete kernel (both grids, all
// kernels), second order on the smooth Maclaurin (1 - R^2)^(3/2) disk on both grids, the log grid's
// inner mass, the deposit's mass and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <random>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/polar_solver.hpp"
#include "lone_particle.hpp"

namespace diskgrav {
namespace {

PolarOptions test_options(PolarKernelSpec kernel = {}) {
  PolarOptions o;
  o.kernel = kernel;
  o.planner = Planner::estimate;
  o.threads = 2;
  return o;
}

std::vector<double> random_density(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> s(n);
  for (double& v : s) v = u(rng);
  return s;
}

// Phi(i, l) = -sum_{j,k} sigma(j, k) w(r_i; ring j, cell k seen from angle phi_l), every pair by itself.
std::vector<double> direct_sum(const PolarGrid& g, const PolarKernelSpec& kernel, const std::vector<double>& sigma) {
  std::vector<double> phi(g.cells(), 0.0);
  const double h = g.hphi();
  for (int l = 0; l < g.nphi; ++l)
    for (int i = 0; i < g.nr; ++i) {
      double sum = 0;
      for (int k = 0; k < g.nphi; ++k)
        for (int j = 0; j < g.nr; ++j)
          sum += sigma[static_cast<std::size_t>(k) * g.nr + j] *
                 polar_kernel_weight(kernel, g.rc(i), g.edge(j), g.edge(j + 1), g.rc(j), k * h - g.phic(l),
                                     (k + 1) * h - g.phic(l));
      phi[static_cast<std::size_t>(l) * g.nr + i] = -sum;
    }
  return phi;
}

double max_abs(std::span<const double> a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

void expect_direct_sum(const PolarGrid& g, const PolarKernelSpec& kernel) {
  const auto sigma = random_density(g.cells(), 7);
  PolarSolver solver(g, test_options(kernel));
  solver.load_grid(sigma);
  solver.solve();
  const auto ref = direct_sum(g, kernel, sigma);
  double worst = 0;
  for (std::size_t c = 0; c < g.cells(); ++c) worst = std::max(worst, std::abs(solver.phi()[c] - ref[c]));
  EXPECT_LE(worst / max_abs(ref), 1e-10) << solver.options();
}

TEST(PolarSolver, UniformGridEqualsDirectSum) {
  const PolarGrid g = PolarGrid::uniform({9, 12, 0.1});
  expect_direct_sum(g, {});
  expect_direct_sum(g, {PolarKernel::plummer_rr, 0.3});
  expect_direct_sum(g, {PolarKernel::plummer, 0.05});
}

TEST(PolarSolver, LogGridEqualsDirectSum) {
  const PolarGrid g = PolarGrid::logarithmic(9, 12, 0.1, 1.0);
  expect_direct_sum(g, {});
  expect_direct_sum(g, {PolarKernel::plummer_rr, 0.3});
}

struct Errors {
  double phi = 0, g = 0;  // max |error| relative to max |exact|, of Phi and of g = (gx, gy)
};

// Phi and g on the cells at r >= r_min (g_r, g_phi turned to Cartesian) against the exact disk.
Errors disk_errors(const PolarGrid& g, const AnalyticDisk& disk, InnerMass inner = InnerMass::excluded,
                   double r_min = 0) {
  auto o = test_options();
  o.inner = inner;
  PolarSolver solver(g, o);
  solver.load_profile(disk);
  solver.solve();
  solver.solve_accelerations();
  double ephi = 0, eg = 0, mphi = 0, mg = 0;
  for (std::size_t c = 0; c < g.cells(); ++c) {
    const Vec2 p = solver.cell_centre(c);
    const double r = std::hypot(p.x, p.y), cs = p.x / r, sn = p.y / r;
    if (r < r_min) continue;
    const Vec2 ex = disk.accel(p.x, p.y);
    const double gx = solver.accel(0)[c] * cs - solver.accel(1)[c] * sn;
    const double gy = solver.accel(0)[c] * sn + solver.accel(1)[c] * cs;
    ephi = std::max(ephi, std::abs(solver.phi()[c] - disk.phi(p.x, p.y)));
    eg = std::max(eg, std::hypot(gx - ex.x, gy - ex.y));
    mphi = std::max(mphi, std::abs(disk.phi(p.x, p.y)));
    mg = std::max(mg, std::hypot(ex.x, ex.y));
  }
  return {ephi / mphi, eg / mg};
}

TEST(PolarSolver, UniformGridSecondOrderOnMaclaurin32) {
  const auto disk = make_disk("maclaurin32");  // sigma = (1 - R^2)^(3/2), radius 1: the grid covers the mass
  const Errors coarse = disk_errors(PolarGrid::uniform({24, 48, 1.0 / 24}), *disk);
  const Errors fine = disk_errors(PolarGrid::uniform({48, 96, 1.0 / 48}), *disk);
  EXPECT_GE(std::log2(coarse.phi / fine.phi), 1.8) << coarse.phi << " " << fine.phi;
  EXPECT_GE(std::log2(coarse.g / fine.g), 1.8) << coarse.g << " " << fine.g;
  EXPECT_LE(fine.phi, 2e-3);
}

TEST(PolarSolver, LogGridSecondOrderOnMaclaurin32) {
  // Axisymmetric: the angular cell integrals are exact, the error is the radial one, second order in
  // ln q. The mass inside r0 = 1e-3 is a central point mass, which misplaces the potential by about
  // (4 - pi) sigma r0 near r0 (a uniform disk's edge value against -M / r): measured from 50 r0 out.
  // The largest error of g sits at the disk edge, where the outer log cells are widest (r ln q = 0.036
  // at nr = 192); its order there is still rising, measured 1.62 from nr = 96 to 192 and 1.78 from 192
  // to 384 (g's max error 5.1e-3 and 1.5e-3 of max |g|), hence the bound 1.7 for g.
  const auto disk = make_disk("maclaurin32");
  const double r0 = 1e-3;
  const Errors coarse = disk_errors(PolarGrid::logarithmic(192, 8, r0, 1.0), *disk, InnerMass::point_mass, 50 * r0);
  const Errors fine = disk_errors(PolarGrid::logarithmic(384, 8, r0, 1.0), *disk, InnerMass::point_mass, 50 * r0);
  EXPECT_GE(std::log2(coarse.phi / fine.phi), 1.8) << coarse.phi << " " << fine.phi;
  EXPECT_GE(std::log2(coarse.g / fine.g), 1.7) << coarse.g << " " << fine.g;
  EXPECT_LE(fine.phi, 1e-4);
}

TEST(PolarSolver, LogGridInnerMassIsACentralPoint) {
  const auto disk = make_disk("maclaurin32");
  const PolarGrid g = PolarGrid::logarithmic(16, 8, 0.1, 1.0);
  auto o = test_options();
  PolarSolver excluded(g, o);
  o.inner = InnerMass::point_mass;
  PolarSolver point(g, o);
  for (PolarSolver* s : {&excluded, &point}) {
    s->load_profile(*disk);
    s->solve();
  }
  const double m_in = point.central_mass();
  EXPECT_NEAR(m_in, 2 * std::numbers::pi / 5 * (1 - std::pow(1 - 0.01, 2.5)), 1e-10);  // int sigma dA over r < 0.1
  EXPECT_NEAR(point.loaded_mass() - excluded.loaded_mass(), m_in, 1e-12);
  for (std::size_t c = 0; c < g.cells(); ++c)
    EXPECT_NEAR(point.phi()[c] - excluded.phi()[c], -m_in / g.rc(static_cast<int>(c % g.nr)), 1e-13);
}

TEST(PolarSolver, DepositKeepsTheMass) {
  const PolarGrid g = PolarGrid::logarithmic(16, 16, 0.1, 1.0);
  auto o = test_options();
  o.inner = InnerMass::point_mass;
  PolarSolver solver(g, o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::vector<double> x(500), y(500), m(500, 0.002);
  for (std::size_t n = 0; n < x.size(); ++n) x[n] = u(rng), y[n] = u(rng);
  x[0] = 0.01, y[0] = 0;  // inside the hole: the central mass
  solver.deposit({x, y, m});
  double inside = 0;
  for (std::size_t n = 0; n < x.size(); ++n) inside += std::hypot(x[n], y[n]) < 0.1 ? m[n] : 0.0;
  EXPECT_NEAR(solver.loaded_mass(), 1.0, 1e-12);
  EXPECT_GT(inside, 0.0);
  EXPECT_NEAR(solver.central_mass(), inside, 1e-15);
  solver.solve();
  solver.solve_accelerations();
  std::vector<Vec2> pts = {{0.3, 0.2}};
  std::vector<double> phi(1);
  std::vector<Vec2> acc(1);
  solver.interpolate(pts, phi, acc);
  EXPECT_LT(phi[0], 0);
  pts[0] = {0.05, 0};  // in the hole
  EXPECT_THROW(solver.interpolate(pts, phi, acc), InputError);
  x[1] = 2.0;  // beyond the grid
  EXPECT_THROW(solver.deposit({x, y, m}), SolveError);
}

TEST(PolarSolver, BadInputRefused) {
  const auto o = test_options();
  EXPECT_THROW(PolarSolver(PolarGrid::uniform({8, 7, 0.1}), o), InputError);
  EXPECT_THROW(PolarSolver(PolarGrid::uniform({8, 8, 0.0}), o), InputError);
  EXPECT_THROW(PolarSolver(PolarGrid::logarithmic(8, 8, 1.0, 0.5), o), InputError);
  EXPECT_THROW(PolarSolver(PolarGrid::logarithmic(8, 8, 0.0, 1.0), o), InputError);
  EXPECT_THROW(PolarSolver(PolarGrid::logarithmic(8, 8, 0.1, 1.0), test_options({PolarKernel::plummer, 0.1})),
               InputError);
  EXPECT_THROW(PolarSolver(PolarGrid::uniform({8, 8, 0.1}), test_options({PolarKernel::plummer_rr, 0})), InputError);
  auto inner = o;
  inner.inner = InnerMass::point_mass;
  EXPECT_THROW(PolarSolver(PolarGrid::uniform({8, 8, 0.1}), inner), InputError);
  // nr^2 (nphi/2 + 1) kernels far beyond any memory: refused before allocating.
  EXPECT_THROW(PolarSolver(PolarGrid::uniform({200000, 4096, 1e-5}), o), InputError);
  PolarSolver solver(PolarGrid::uniform({8, 8, 0.1}), o);
  EXPECT_THROW(solver.load_grid(std::vector<double>(63, 1.0)), InputError);
  std::vector<double> sigma(64, 1.0);
  sigma[5] = -1;
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  sigma[5] = std::nan("");
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  EXPECT_THROW(parse_inner_mass("keep"), InputError);
  EXPECT_THROW(parse_radial_spacing("cosh"), InputError);
}

// The lone particle's self-force (not zero on polar grids, as on the cylinder: docs/cylindrical-solver.md),
// in units of 1 / A, the pull of the unit mass at one cell size sqrt(A), A the area of the cells
// around the particle. Measured: uniform grid at most 0.066 (far out 0.020 of 1 / hr^2, like the
// cylinder's); log grid at most 0.98, its linear-in-ln r weights being no match for the cells' areas.
TEST(PolarSolver, LoneParticleSelfForceBounded) {
  const auto o = test_options();
  const PolarGrid grids[] = {PolarGrid::uniform({32, 64, 1.0 / 32}), PolarGrid::logarithmic(32, 64, 0.01, 1.0)};
  for (const PolarGrid& g : grids) {
    PolarSolver solver(g, o);
    double worst = 0, far_out = 0;
    for (const double u : {0.3, 0.5, 0.7, 1.3, 2.6, 4.35, 10.2, 12.5, 20.5, 29.7})
      for (const double f : {0.1, 0.5, 0.8}) {
        const double r = g.is_log() ? g.rc(0) * std::pow(g.q, u) : u * g.hr, angle = (7 + f) * g.hphi();
        const auto p = testing::lone_particle(solver, r * std::cos(angle), r * std::sin(angle));
        EXPECT_NEAR(p.mass, 1.0, 1e-14);
        EXPECT_LT(p.phi, 0);
        const double area = g.cell_area(std::min(static_cast<int>(u), g.nr - 1));
        const double scale = g.is_log() ? area : std::max(r, g.rc(0)) * g.hr * g.hphi();
        worst = std::max(worst, p.force * scale);
        if (!g.is_log() && u >= 10) far_out = std::max(far_out, p.force * g.hr * g.hr);
      }
    std::printf("%s grid: self-force x A at most %.3f; far out x hr^2 %.4f\n",
                std::string(radial_spacing_name(g.spacing)).c_str(), worst, far_out);
    EXPECT_LE(worst, g.is_log() ? 1.0 : 0.1);
    EXPECT_LE(far_out, 0.05);
  }
}

}  // namespace
}  // namespace diskgrav
