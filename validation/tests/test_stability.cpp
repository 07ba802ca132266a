// The `diskgrav stability` studies on small grids: the physics each study is meant to show (the default
// omega at the scanned optimum, warm starts cheaper than cold ones after a small change, the boundary
// error falling geometrically with the multipole order and with the cylinder's radius), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/boundary_study.hpp"
#include "diskgrav/omega_study.hpp"
#include "diskgrav/warm_start_study.hpp"

namespace diskgrav {
namespace {

StudyCylinder small_cylinder(int nr, int nphi) {
  StudyCylinder c;
  c.nr = nr;
  c.nphi = nphi;
  c.planner = Planner::estimate;
  return c;
}

TEST(StabilityOmega, DefaultLiesAtTheScannedOptimum) {
  OmegaConfig cfg;
  cfg.cylinder = small_cylinder(32, 32);
  cfg.harmonics = {0, 8, 16};  // 16: the Nyquist harmonic of nphi = 32
  cfg.max_iter = 3000;
  const OmegaStudy s = run_omega_study(cfg);
  ASSERT_EQ(s.series.size(), 3u);
  for (const OmegaSeries& o : s.series) {
    const std::string at = "m = " + std::to_string(o.m) + ": default " + std::to_string(o.default_omega) + " (" +
                           std::to_string(o.default_iterations) + " sweeps), plateau [" + std::to_string(o.best_omega) +
                           ", " + std::to_string(o.best_omega_end) + "] (" + std::to_string(o.best_iterations) + ")";
    if (o.m < 16) {
      EXPECT_LE(o.distance, 0.02) << at;
      EXPECT_LE(o.default_iterations, o.best_iterations + 2) << at;
    } else {
      // The Nyquist harmonic's solution stays near the clumps, where m^2/r^2 dominates: the modes a cold
      // start excites are damped fastest near omega = 1, below the asymptotic (Young) optimum, which
      // belongs to a mode at the cylinder's edge that this density hardly excites (docs/stability.md).
      // The default still costs at most about twice the few sweeps of the optimum.
      EXPECT_LE(o.default_iterations, 2 * o.best_iterations + 2) << at;
      EXPECT_LT(o.best_omega_end, o.default_omega + 0.02) << at;
    }
  }
  // m = 0 (the axis acts like a Neumann boundary) wants a far larger omega than high m.
  EXPECT_GT(s.series[0].default_omega - s.series[2].default_omega, 0.4);
  // Towards 2 the sweeps blow up: omega = 1.998 needs several times the optimum's, or hits the cap.
  const OmegaSeries& m0 = s.series[0];
  const OmegaPoint& last = m0.points.back();
  EXPECT_NEAR(last.omega, 1.998, 1e-12);
  EXPECT_TRUE(!last.converged || last.iterations > 4 * m0.best_iterations);
  // Gauss-Seidel (omega = 1) is far slower than the optimum for m = 0.
  for (const OmegaPoint& p : m0.points)
    if (std::abs(p.omega - 1) < 1e-12) EXPECT_GT(p.iterations, 5 * m0.best_iterations);
}

TEST(StabilityWarmStart, WarmBeatsColdAfterSmallRotation) {
  WarmStartConfig cfg;
  cfg.cylinder = small_cylinder(32, 32);
  cfg.cases = {"rotate-0.01", "new-clumps"};
  cfg.curve_sweeps = 400;
  cfg.cartesian_repeats = 1;
  const WarmStartStudy s = run_warm_start_study(cfg);
  ASSERT_EQ(s.cases.size(), 2u);
  const WarmCase& turn = s.cases[0];
  EXPECT_GT(turn.floor, 1e-5);
  EXPECT_LT(turn.floor, 1e-2);
  // Small rotation: warm reaches the discretisation error in far fewer sweeps than cold, by either measure.
  ASSERT_TRUE(turn.warm.to_floor.reached);
  ASSERT_TRUE(turn.cold.to_floor.reached);
  EXPECT_LT(2 * turn.warm.to_floor.total_sweeps, turn.cold.to_floor.total_sweeps);
  ASSERT_GT(turn.warm.budget_to_floor, 0);
  ASSERT_GT(turn.cold.budget_to_floor, 0);
  EXPECT_LT(turn.warm.budget_to_floor, turn.cold.budget_to_floor);
  // The paper's one sweep per step: after a small rotation it is already near the floor (the stale
  // potential's error shrinks), while one cold sweep is nowhere near it.
  EXPECT_LT(turn.warm.budgets[0].error, turn.stale_error);
  EXPECT_LT(turn.warm.budgets[0].error, 0.1 * turn.cold.budgets[0].error);
  // More sweeps from the warm state never make it worse.
  EXPECT_LE(turn.warm.budgets[2].error, turn.warm.budgets[0].error);
  // New clumps: a much larger change, so the warm start gains far less.
  const WarmCase& clumps = s.cases[1];
  EXPECT_GT(clumps.change, 10 * turn.change);
  EXPECT_GT(clumps.warm.budgets[0].error, 3 * turn.warm.budgets[0].error);
  // The matched Cartesian grid (h = hr, the square covering the cylinder) was timed and solves the
  // same density to the accuracy of its kernel (times themselves are not asserted: machine noise).
  EXPECT_EQ(turn.cartesian.n, 2 * cfg.cylinder.nr);
  EXPECT_GT(turn.cartesian.seconds, 0);
  EXPECT_LT(turn.cartesian.error_l2, 1e-2);
}

TEST(StabilityBoundary, ErrorFallsGeometricallyWithOrderAndRadius) {
  BoundaryConfig cfg;
  cfg.cells_per_radius = 16;
  cfg.nphi = 32;
  cfg.ratios = {1.5, 2.5};
  cfg.orders = {0, 2, 4, 6, 8};
  cfg.planner = Planner::estimate;
  const BoundaryStudy s = run_boundary_study(cfg);
  ASSERT_EQ(s.series.size(), 2u);
  for (const BoundarySeries& b : s.series) {
    for (std::size_t n = 1; n < b.rows.size(); ++n)
      EXPECT_LT(b.rows[n].boundary.l2, b.rows[n - 1].boundary.l2)
          << "ratio " << b.ratio << " order " << b.rows[n].order;
    // On the faces each order lowers the expansion's error by a little less than R_disk / R (the disk's
    // smooth rim makes its high moments fall faster than a ring's), and inside the disk faster still.
    EXPECT_LT(b.value_fit_factor, b.disk_factor) << "ratio " << b.ratio;
    EXPECT_GT(b.value_fit_factor, 0.5 * b.disk_factor) << "ratio " << b.ratio;
    EXPECT_LT(b.fit_factor, b.value_fit_factor) << "ratio " << b.ratio;
    // With enough orders only the interior discretisation error is left: the direct-sum boundary's.
    EXPECT_NEAR(b.rows.back().error.l2, b.floor.l2, 0.02 * b.floor.l2) << "ratio " << b.ratio;
  }
  // That floor depends on hr, not on the cylinder's radius.
  EXPECT_NEAR(s.series[0].floor.l2, s.series[1].floor.l2, 0.05 * s.series[0].floor.l2);
  // A wider cylinder: smaller boundary error at every order, and a faster fall per order.
  for (std::size_t n = 0; n < cfg.orders.size(); ++n)
    EXPECT_LT(s.series[1].rows[n].boundary.l2, s.series[0].rows[n].boundary.l2);
  EXPECT_LT(s.series[1].fit_factor, s.series[0].fit_factor);
}

TEST(StabilityInput, BadConfigurationsAreInputErrors) {
  OmegaConfig omega;
  omega.omegas = {0.5, 2.0};
  EXPECT_THROW(run_omega_study(omega), InputError);
  omega.omegas = {0.0};
  EXPECT_THROW(omega.validate(), InputError);
  omega.omegas = {};
  omega.harmonics = {65};  // nphi = 128: harmonics 0 .. 64
  EXPECT_THROW(omega.validate(), InputError);
  omega.harmonics = {0};
  omega.cylinder.nr = 0;
  EXPECT_THROW(omega.validate(), InputError);
  WarmStartConfig warm;
  warm.budgets = {0};
  EXPECT_THROW(warm.validate(), InputError);
  warm.budgets = {1};
  warm.cases = {"spin"};
  EXPECT_THROW(warm.validate(), InputError);
  BoundaryConfig boundary;
  boundary.ratios = {1.0};
  EXPECT_THROW(boundary.validate(), InputError);
  boundary.ratios = {2};
  boundary.orders = {40};
  EXPECT_THROW(boundary.validate(), InputError);
}

}  // namespace
}  // namespace diskgrav
