// Cylindrical solver (angular FFT + per-harmonic block SOR or direct solve): accuracy against exact
// potentials and its order, SOR against the direct solution, the optimal omega, warm starts, the
// multipole boundary, the cloud-in-cell pair, and the refusal of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/multipole_boundary.hpp"
#include "lone_particle.hpp"

namespace diskgrav {
namespace {

constexpr double pi = std::numbers::pi;

CylindricalOptions test_options() {
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.threads = 2;
  return o;
}

// The exact potential of a disk as the test-only boundary.
CylindricalOptions exact_boundary_options(const AnalyticDisk& disk) {
  CylindricalOptions o = test_options();
  o.exact_boundary = [&disk](double r, double phi, double z) {
    return disk.phi3d(r * std::cos(phi), r * std::sin(phi), z);
  };
  return o;
}

// make_disk("kuzmin")'s scale length, from Phi(0) = -M / a.
double kuzmin_scale(const AnalyticDisk& kuzmin) { return -kuzmin.mass() / kuzmin.phi(0, 0); }

// Cell averages of a disk on the grid, laid out a[k*nr + i] (what load_profile loads).
std::vector<double> cell_averages(const AnalyticDisk& disk, const CylindricalGrid& g) {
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
Errors plane_errors(const CylindricalSolver& s, std::span<const double> field, Exact exact) {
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

double max_rel_diff(std::span<const double> a, std::span<const double> b) {
  double d = 0, m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    m = std::max(m, std::abs(b[i]));
  }
  return d / m;
}

// A random density on rings i < filled (the rest empty, so the multipole boundary is valid).
std::vector<double> random_density(const CylindricalGrid& g, int filled, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> s(g.cells(), 0.0);
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < filled; ++i) s[static_cast<std::size_t>(k) * g.nr + i] = u(rng);
  return s;
}

// The in-plane Phi of sigma by the direct method, from a fresh solver with options o otherwise.
std::vector<double> direct_phi(const CylindricalGrid& g, CylindricalOptions o, const std::vector<double>& sigma) {
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  solver.load_grid(sigma);
  solver.solve();
  return {solver.phi().begin(), solver.phi().end()};
}

// ---- Accuracy against exact potentials ----

TEST(CylindricalSolver, KuzminInteriorFieldMatchesExact) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  const CylindricalGrid g{32, 8, 4 * a / 32};
  auto o = exact_boundary_options(*disk);
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  solver.load_profile(*disk);
  solver.solve();
  // Every level z_j of the 3D solution against Phi(R, z) = -M / sqrt(R^2 + (a + z)^2).
  std::vector<double> level(g.cells());
  double worst = 0;
  for (int j = 0; j < solver.domain().nz; ++j) {
    const double z = solver.domain().zc(j);
    solver.potential_at_height(z, level);
    for (std::size_t c = 0; c < g.cells(); ++c) {
      const Vec2 p = solver.cell_centre(c);
      worst = std::max(worst, std::abs(level[c] - disk->phi3d(p.x, p.y, z)));
    }
  }
  EXPECT_LE(worst / std::abs(disk->phi(0, 0)), 1e-3);
}

TEST(CylindricalSolver, KuzminInPlaneSecondOrder) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  Errors phi_err[2], gr_err[2];
  for (int level = 0; level < 2; ++level) {
    const int nr = 32 << level;  // hr = hz halved
    const CylindricalGrid g{nr, 8, 4 * a / nr};
    auto o = exact_boundary_options(*disk);
    o.control.method = SolveMethod::direct;
    CylindricalSolver solver(g, o);
    solver.load_profile(*disk);
    solver.solve();
    solver.solve_accelerations();
    phi_err[level] = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
    gr_err[level] = plane_errors(solver, solver.accel(0), [&](double x, double y) {
      const Vec2 gx = disk->accel(x, y);
      return (gx.x * x + gx.y * y) / std::hypot(x, y);
    });
  }
  const double phi_order = std::log2(phi_err[0].max_rel / phi_err[1].max_rel);
  const double gr_order = std::log2(gr_err[0].max_rel / gr_err[1].max_rel);
  EXPECT_GE(phi_order, 1.8) << phi_err[0].max_rel << " -> " << phi_err[1].max_rel;
  EXPECT_LE(phi_err[1].max_rel, 1e-3);
  EXPECT_GE(gr_order, 1.8) << gr_err[0].max_rel << " -> " << gr_err[1].max_rel;
  EXPECT_LE(gr_err[1].max_rel, 2e-3);
}

TEST(CylindricalSolver, SofteningReadsThePotentialAtHeightEps) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  const CylindricalGrid g{32, 8, 4 * a / 32};
  auto o = exact_boundary_options(*disk);
  o.control.method = SolveMethod::direct;
  o.softening = 2.3 * g.hr;  // between two cell centres
  CylindricalSolver solver(g, o);
  solver.load_profile(*disk);
  solver.solve();
  // The thin disk softened as 1/sqrt(r^2 + eps^2) is the potential at height eps.
  const auto err =
      plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi3d(x, y, o.softening); });
  EXPECT_LE(err.max_rel, 4e-3);  // the in-plane error of this grid is 3e-3
  // And it differs from the unsoftened in-plane potential by far more than that.
  const auto plain = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
  EXPECT_GE(plain.max_rel, 0.05);
}

TEST(CylindricalSolver, ClumpsNonAxisymmetricWithinBound) {
  const auto disk = make_disk("clumps");       // off-centre Gaussian clumps on a Maclaurin-type disk of radius 1
  const CylindricalGrid g{64, 128, 2.0 / 64};  // the paper's cylinder: twice the disk radius
  CylindricalSolver solver(g, test_options());
  solver.load_profile(*disk);
  const SolveReport& report = solver.solve();
  EXPECT_TRUE(report.converged);
  EXPECT_LE(report.residual, solver.control().tol);
  const auto err = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
  EXPECT_LE(err.l2_rel, 2e-3);
  EXPECT_LE(err.max_rel, 3e-2);
  // The clumps put real content into m > 0, which needed sweeps of its own.
  EXPECT_GT(solver.harmonic_status(3).iterations, 0);
  EXPECT_GT(solver.harmonic_status(0).iterations, solver.harmonic_status(20).iterations);
}

// ---- SOR, the direct method and omega ----

TEST(CylindricalSolver, SorConvergesToDirectSolution) {
  const CylindricalGrid g{32, 64, 1.0 / 32};
  const auto sigma = random_density(g, 24, 3);
  auto o = test_options();
  o.control.tol = 1e-11;
  CylindricalSolver sor(g, o);
  sor.load_grid(sigma);
  const SolveReport& r = sor.solve();
  EXPECT_LE(r.residual, 1e-11);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(max_rel_diff(sor.phi(), direct_phi(g, o, sigma)), 1e-9);
}

TEST(CylindricalSolver, ThreadCountDoesNotChangeTheAnswer) {
  // Harmonics are independent and each is solved by one thread, so the result is bit for bit the same.
  const CylindricalGrid g{24, 32, 1.0 / 24};
  const auto sigma = random_density(g, 18, 11);
  std::vector<double> phi[2];
  long iterations[2];
  for (int threads : {1, 2}) {
    auto o = test_options();
    o.threads = threads;
    CylindricalSolver solver(g, o);
    solver.load_grid(sigma);
    iterations[threads - 1] = solver.solve().iterations;
    phi[threads - 1].assign(solver.phi().begin(), solver.phi().end());
  }
  EXPECT_EQ(iterations[0], iterations[1]);
  EXPECT_EQ(phi[0], phi[1]);
}

TEST(CylindricalSolver, DirectResidualBelow1e12FromAnyState) {
  const CylindricalGrid g{32, 32, 1.0 / 32};
  const auto first = random_density(g, 20, 1), second = random_density(g, 28, 2);
  auto o = test_options();
  o.control.budget = 2;  // leaves an unconverged state of another density behind
  CylindricalSolver solver(g, o);
  solver.load_grid(first);
  EXPECT_GT(solver.solve().residual, 1e-4);
  SolveControl c = solver.control();
  c.method = SolveMethod::direct;
  solver.set_control(c);
  solver.load_grid(second);
  const SolveReport& r = solver.solve();
  EXPECT_LT(r.residual, 1e-12);
  for (int m = 0; m < solver.harmonic_count(); ++m) EXPECT_EQ(solver.harmonic_status(m).iterations, 0);
  // The same answer as from a fresh solver: the previous state is not read.
  EXPECT_LE(max_rel_diff(solver.phi(), direct_phi(g, o, second)), 1e-15);
}

TEST(CylindricalSolver, WarmStartAfterOneCellRotationNeedsFarFewerIterations) {
  // The paper's case: a mostly axisymmetric disk that changes a little between steps. A Maclaurin disk
  // with a 10 % two-armed spiral, sigma (1 + 0.1 cos(2 phi + 3 r)), then the same turned by one cell.
  const auto disk = make_disk("maclaurin");
  const CylindricalGrid g{32, 64, 2.0 / 32};
  auto spiral = [&](int turn) {
    auto sigma = cell_averages(*disk, g);
    for (int k = 0; k < g.nphi; ++k)
      for (int i = 0; i < g.nr; ++i)
        sigma[k * g.nr + i] *= 1 + 0.1 * std::cos(2 * g.phic((k + g.nphi - turn) % g.nphi) + 3 * g.rc(i));
    return sigma;
  };
  auto o = test_options();
  o.control.tol = 1e-6;
  CylindricalSolver solver(g, o);
  solver.load_grid(spiral(0));
  solver.solve();
  solver.load_grid(spiral(1));
  const long warm = solver.solve().iterations;
  EXPECT_EQ(solver.harmonic_status(0).iterations, 0);  // a rotation leaves m = 0 as it was
  const std::vector<double> warm_phi(solver.phi().begin(), solver.phi().end());
  SolveControl c = solver.control();
  c.start = StartMode::cold;
  solver.set_control(c);
  const long cold = solver.solve().iterations;
  EXPECT_LE(3 * warm, cold) << "warm " << warm << ", cold " << cold;
  // Both reach the tolerance, so they agree far below the discretisation error.
  EXPECT_LE(max_rel_diff(warm_phi, solver.phi()), 1e-5);
  // Starting from the boundary values converges to the same answer.
  c.start = StartMode::boundary;
  solver.set_control(c);
  EXPECT_TRUE(solver.solve().converged);
  EXPECT_LE(max_rel_diff(warm_phi, solver.phi()), 1e-5);
}

// Iterations to tolerance from a cold start versus omega, for one harmonic: a coarse scan over (0, 2),
// then a fine one around its best. Sweeps beyond `cap` count as not optimal.
struct Scan {
  double best = 0;         // omega with the fewest iterations (the first of a plateau)
  double plateau_end = 0;  // last omega with that count
  long iterations = 0;
};
Scan scan_omega(CylindricalSolver& s, int m, long cap) {
  SolveControl c = s.control();
  c.max_iter = cap;
  s.set_control(c);
  auto iterations = [&](double w) {
    s.set_omega(m, w);
    try {
      return s.solve_harmonic(m).iterations;
    } catch (const SolveError&) {
      return cap + 1;
    }
  };
  Scan scan{0, 0, cap + 1};
  auto visit = [&](double w) {
    const long n = iterations(w);
    if (n < scan.iterations)
      scan = {w, w, n};
    else if (n == scan.iterations)
      scan.plateau_end = w;
  };
  for (int n = 1; n < 100; ++n) visit(0.02 * n);
  const double centre = scan.best;
  scan = {0, 0, cap + 1};
  for (int n = -20; n <= 20; ++n)
    if (centre + 0.002 * n < 2) visit(centre + 0.002 * n);
  return scan;
}

TEST(CylindricalSolver, DefaultOmegaNearScannedOptimum) {
  const CylindricalGrid g{32, 128, 1.0 / 32};
  auto o = test_options();
  o.control.tol = 1e-10;
  o.control.start = StartMode::cold;
  CylindricalSolver solver(g, o);
  solver.load_grid(random_density(g, 24, 5));
  for (int m : {0, 8, 64}) {
    const double chosen = solver.omega(m);
    EXPECT_EQ(chosen, solver.optimal_omega(m));
    const long at_default = solver.solve_harmonic(m).iterations;
    const Scan scan = scan_omega(solver, m, 3 * at_default);
    // Distance from the default to the scan's optimal plateau.
    const double distance = std::max({0.0, scan.best - chosen, chosen - scan.plateau_end});
    EXPECT_LE(distance, 0.02) << "m = " << m << ": default " << chosen << " (" << at_default
                              << " sweeps), scan optimum [" << scan.best << ", " << scan.plateau_end << "] ("
                              << scan.iterations << " sweeps)";
    EXPECT_LE(at_default, scan.iterations + 2) << "m = " << m;
  }
  // The harmonics want very different omegas: one shared value would cost several times the sweeps.
  EXPECT_GT(solver.optimal_omega(0) - solver.optimal_omega(64), 0.5);
}

TEST(CylindricalSolver, OmegaOutsideZeroTwoIsRejected) {
  const CylindricalGrid g{16, 16, 1.0 / 16};
  for (double w : {2.0, 2.5, -0.5, std::nan("")}) {
    auto o = test_options();
    o.omega = w;
    EXPECT_THROW(CylindricalSolver(g, o), InputError) << "omega " << w;
  }
  auto o = test_options();
  o.omega = 1.99;
  CylindricalSolver solver(g, o);
  EXPECT_EQ(solver.omega(3), 1.99);
  EXPECT_THROW(solver.set_omega(0, 0.0), InputError);
  EXPECT_THROW(solver.set_omega(0, 2.0), InputError);
  EXPECT_THROW(solver.set_omega(solver.harmonic_count(), 1.5), InputError);
  solver.set_omega(0, 1.5);
  EXPECT_EQ(solver.omega(0), 1.5);
}

TEST(CylindricalSolver, FixedBudgetRunsExactlyNSweepsWithoutFailing) {
  const CylindricalGrid g{24, 32, 1.0 / 24};
  auto o = test_options();
  o.control.budget = 3;
  o.control.tol = 1e-14;
  o.control.start = StartMode::cold;
  CylindricalSolver solver(g, o);
  solver.load_grid(random_density(g, 18, 7));
  const SolveReport r = solver.solve();  // does not throw although far from the tolerance
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual, 1e-8);
  EXPECT_TRUE(std::isfinite(r.residual));
  for (int m = 0; m < solver.harmonic_count(); ++m) EXPECT_EQ(solver.harmonic_status(m).iterations, 3);
  EXPECT_EQ(r.iterations, 3L * solver.harmonic_count());
  // A larger budget gets further (SOR's residual is not monotone over a few sweeps, so 20 times more).
  SolveControl c = solver.control();
  c.budget = 60;
  solver.set_control(c);
  EXPECT_LT(solver.solve().residual, 0.1 * r.residual);
  EXPECT_EQ(solver.harmonic_status(0).iterations, 60);
}

TEST(CylindricalSolver, NonConvergenceWithinMaxIterNamesTheHarmonic) {
  const CylindricalGrid g{24, 32, 1.0 / 24};
  auto o = test_options();
  o.control.max_iter = 5;
  o.control.tol = 1e-12;
  CylindricalSolver solver(g, o);
  solver.load_grid(random_density(g, 18, 8));
  try {
    solver.solve();
    FAIL() << "expected SolveError";
  } catch (const SolveError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m = 0"), std::string::npos) << what;
    EXPECT_NE(what.find("residual"), std::string::npos) << what;
  }
  EXPECT_FALSE(solver.report().converged);
}

// ---- The multipole boundary ----

TEST(MultipoleBoundary, OrderTwoIsMacCullagh) {
  const CylindricalGrid g{16, 24, 1.0 / 16};
  const auto sigma = random_density(g, 10, 4);
  MultipoleExpansion e(2);
  e.compute(g, sigma);
  // Phi = -M/rho - (Ix + Iy + Iz - 3 I0) / (2 rho^3) about the centre of mass, I0 about the line to the
  // point, from the cell masses.
  for (const auto& p : {std::array<double, 3>{1.3, 0.4, 0.2}, {-0.7, 1.1, 0.9}, {0.1, -0.2, 1.6}}) {
    const double dx = p[0] - e.centre().x, dy = p[1] - e.centre().y, dz = p[2];
    const double rho = std::sqrt(dx * dx + dy * dy + dz * dz);
    double M = 0, Ix = 0, Iy = 0, Iz = 0, I0 = 0;
    for (int k = 0; k < g.nphi; ++k)
      for (int i = 0; i < g.nr; ++i) {
        const double q = sigma[k * g.nr + i] * g.cell_area(i);
        const double x = g.rc(i) * std::cos(g.phic(k)) - e.centre().x, y = g.rc(i) * std::sin(g.phic(k)) - e.centre().y;
        const double along = (x * dx + y * dy) / rho;
        M += q;
        Ix += q * y * y;
        Iy += q * x * x;
        Iz += q * (x * x + y * y);
        I0 += q * (x * x + y * y - along * along);
      }
    const double maccullagh = -M / rho - (Ix + Iy + Iz - 3 * I0) / (2 * rho * rho * rho);
    EXPECT_NEAR(e.potential(p[0], p[1], p[2]), maccullagh, 1e-13 * std::abs(maccullagh));
  }
  double mass = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) mass += sigma[k * g.nr + i] * g.cell_area(i);
  EXPECT_NEAR(e.mass(), mass, 1e-14);
}

// The boundary the expansion approximates: the potential of the cell masses summed directly.
double direct_boundary(const CylindricalGrid& g, const std::vector<double>& sigma, double r, double phi, double z) {
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  double p = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const double q = sigma[k * g.nr + i] * g.cell_area(i);
      if (q == 0) continue;
      const double dx = x - g.rc(i) * std::cos(g.phic(k)), dy = y - g.rc(i) * std::sin(g.phic(k));
      p -= q / std::sqrt(dx * dx + dy * dy + z * z);
    }
  return p;
}

TEST(MultipoleBoundary, HigherOrdersConvergeToTheDirectSum) {
  const CylindricalGrid g{16, 24, 1.0 / 16};
  const auto sigma = random_density(g, 10, 6);
  double previous = INFINITY;
  for (int order : {0, 2, 4, 8, 16}) {
    MultipoleExpansion e(order);
    e.compute(g, sigma);
    const double exact = direct_boundary(g, sigma, 1.0, 0.3, 0.1);
    const double err = std::abs(e.potential(std::cos(0.3), std::sin(0.3), 0.1) - exact) / std::abs(exact);
    EXPECT_LT(err, previous) << "order " << order;
    previous = err;
  }
  EXPECT_LT(previous, 1e-5);
}

// A disk drifted off the axis (rings i < 10 of 16 filled, a clump in one sector of ring 8 that moves
// the centre of mass about 0.1 off the axis, and a light ring 13 out to r = 0.875, as stray particles
// near the removal radius): the sphere about the centre of mass that holds all the mass reaches the side
// face, so the expansion about it is refused, while all the mass lies inside R. compute(domain, ...)
// expands about the axis instead; that series converges to the direct sum too.
TEST(MultipoleBoundary, DriftedDiskIsExpandedAboutTheAxis) {
  const CylinderDomain d{{16, 24, 1.0 / 16}, 16, 1.0 / 16};
  const CylindricalGrid& g = d.plane;
  auto sigma = random_density(g, 10, 8);
  sigma[8] += 20.0;  // k = 0, i = 8
  for (int k = 0; k < g.nphi; ++k) sigma[static_cast<std::size_t>(k) * g.nr + 13] = 0.01 * (1 + k % 3);
  std::vector<double> side(static_cast<std::size_t>(g.nphi) * d.nz), top(g.cells());
  MultipoleExpansion about_mass(2);
  about_mass.compute(g, sigma);
  ASSERT_GT(std::hypot(about_mass.centre().x, about_mass.centre().y), 1.0 / 16);
  EXPECT_THROW(about_mass.evaluate_boundary(d, side, top), SolveError);
  double previous = INFINITY;
  for (int order : {2, 4, 8, 16}) {
    MultipoleExpansion e(order);
    e.compute(d, sigma);
    EXPECT_EQ(e.centre().x, 0.0);
    EXPECT_EQ(e.centre().y, 0.0);
    EXPECT_LT(e.mass_radius(), g.radius());
    ASSERT_NO_THROW(e.evaluate_boundary(d, side, top));
    double err = 0, scale = 0;
    for (int k = 0; k < g.nphi; ++k)
      for (int j = 0; j < d.nz; ++j) {
        const double exact = direct_boundary(g, sigma, g.radius(), g.phic(k), d.zc(j));
        err = std::max(err, std::abs(side[static_cast<std::size_t>(k) * d.nz + j] - exact));
        scale = std::max(scale, std::abs(exact));
      }
    std::printf("order %d about the axis: side-face error %.2e of max |Phi|\n", order, err / scale);
    EXPECT_LT(err / scale, previous) << "order " << order;
    previous = err / scale;
  }
  EXPECT_LT(previous, 1e-3);
  // A disk on the axis keeps its centre of mass: the same call changes nothing there.
  const auto centred = random_density(g, 10, 6);
  MultipoleExpansion a(2), b(2);
  a.compute(g, centred);
  b.compute(d, centred);
  EXPECT_EQ(a.centre().x, b.centre().x);
  EXPECT_EQ(a.centre().y, b.centre().y);
  EXPECT_EQ(a.potential(1.0, 0.3, 0.2), b.potential(1.0, 0.3, 0.2));
}

TEST(CylindricalSolver, HigherMultipoleOrderIsMoreAccurate) {
  // A tight cylinder (1.25 disk radii), where the order-2 boundary error dominates.
  const auto disk = make_disk("clumps");
  const CylindricalGrid g{40, 64, 1.25 / 40};
  const auto sigma = cell_averages(*disk, g);
  auto o = test_options();
  o.control.method = SolveMethod::direct;
  o.exact_boundary = [&](double r, double phi, double z) { return direct_boundary(g, sigma, r, phi, z); };
  const auto reference = direct_phi(g, o, sigma);  // the same grid with the boundary of infinite order
  o.exact_boundary = nullptr;
  double previous = INFINITY, first_vs_exact = 0, last_vs_exact = 0;
  for (int order : {2, 4, 8}) {
    o.multipole_order = order;
    CylindricalSolver solver(g, o);
    solver.load_grid(sigma);
    solver.solve();
    const double boundary_error = max_rel_diff(solver.phi(), reference);
    EXPECT_LT(boundary_error, 0.5 * previous) << "order " << order;
    previous = boundary_error;
    const double vs_exact =
        plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); }).l2_rel;
    (order == 2 ? first_vs_exact : last_vs_exact) = vs_exact;
  }
  EXPECT_LT(last_vs_exact, 0.7 * first_vs_exact);
}

TEST(CylindricalSolver, MassReachingTheOuterRingIsRefused) {
  const CylindricalGrid g{16, 16, 1.0 / 16};
  auto sigma = random_density(g, 10, 9);
  sigma[5 * g.nr + g.nr - 1] = 0.5;  // one cell of the outermost ring
  CylindricalSolver solver(g, test_options());
  solver.load_grid(sigma);
  try {
    solver.solve();
    FAIL() << "expected SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("outermost ring"), std::string::npos) << e.what();
  }
  // An off-centre mass inside R whose centre of mass is far from the axis (the sphere about it that
  // holds the mass crosses the side face) is not refused: the boundary is expanded about the axis
  // (MultipoleBoundary.DriftedDiskIsExpandedAboutTheAxis).
  std::vector<double> lopsided(g.cells(), 0.0);
  for (int k = 0; k < 3; ++k) lopsided[k * g.nr + 13] = 1.0;
  solver.load_grid(lopsided);
  ASSERT_NO_THROW(solver.solve());
  for (const double v : solver.phi()) ASSERT_TRUE(std::isfinite(v) && v < 0);
}

// ---- Cloud in cell ----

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

// ---- Bad input ----

TEST(CylindricalSolver, InvalidOptionsAreRefused) {
  const CylindricalGrid g{16, 16, 1.0 / 16};
  auto with = [&](auto change) {
    auto o = test_options();
    change(o);
    return o;
  };
  EXPECT_THROW(CylindricalSolver(CylindricalGrid{16, 15, 0.1}, test_options()), InputError);  // odd nphi
  EXPECT_THROW(CylindricalSolver(CylindricalGrid{16, 16, -0.1}, test_options()), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.tol = 0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.tol = -1e-6; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.max_iter = 0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.multipole_order = MultipoleExpansion::max_order + 1; })),
               InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.softening = 2.0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 2; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 17; })), InputError);  // odd
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 10, o.hz = 0.1, o.zmax = 2.0; })), InputError);
  const CylindricalSolver tall(g, with([](auto& o) { o.zmax = 2.0; }));
  EXPECT_EQ(tall.domain().nz, 32);
  CylindricalSolver solver(g, test_options());
  auto sigma = random_density(g, 8, 1);
  sigma[3] = -1;
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  sigma[3] = std::nan("");
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  sigma.pop_back();
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  const double x[] = {0.0, 0.99}, y[] = {0.0, 0.0}, m[] = {1.0, 1.0};
  EXPECT_THROW(solver.deposit({x, y, m}), SolveError);
  const double mm[] = {-1.0, 1.0};
  EXPECT_THROW(solver.deposit({x, y, mm}), InputError);  // the first bad particle's error: its mass
}

}  // namespace
}  // namespace diskgrav
