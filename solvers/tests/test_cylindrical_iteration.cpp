// Cylindrical solver: block SOR against the direct solution, the optimal omega, warm starts, fixed
// budgets and non-convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cylindrical_test_util.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {
using namespace testing;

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
  for (double w : {0.0, 2.0, 2.5, -0.5, std::nan("")}) {  // 0 is no sentinel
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

}  // namespace
}  // namespace diskgrav
