// The accuracy harness's warm rows (`diskgrav accuracy --warm-iterations`): the cylindrical SOR solve
// after the density turned rigidly by 0.01 rad, from the converged solution of the unturned density,
// with a fixed sweep budget, judged against the turned disk's exact potential; and the turned disk
// itself (analytic_disk.hpp's rotated_disk).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "diskgrav/accuracy.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {

AccuracyConfig warm_config(std::vector<std::string> disks) {
  AccuracyConfig cfg;
  cfg.cartesian = false;
  cfg.cylindrical = true;
  cfg.methods = {"sor", "direct"};
  cfg.disks = std::move(disks);
  cfg.ns = {64};  // 64x256x64: at n = 32 the turn's change is below the discretisation error
  cfg.warm_iterations = {1, 5, 15};
  cfg.planner = Planner::estimate;
  cfg.threads = 1;
  return cfg;
}

const AccuracyRow& find(const std::vector<AccuracyRow>& rows, const std::string& disk, const std::string& kernel,
                        const std::string& start, long budget) {
  for (const AccuracyRow& r : rows)
    if (r.disk == disk && r.kernel == kernel && r.start == start && r.budget == budget) return r;
  throw std::logic_error("no row " + disk + " " + kernel + " " + start + " " + std::to_string(budget));
}

TEST(AccuracyWarm, ClumpsWarmRowsApproachTheColdErrorWithTheBudget) {
  const auto rows = run_accuracy(warm_config({"clumps"}));
  // cold SOR, direct, then warm 1, 5, 15.
  ASSERT_EQ(rows.size(), 5u);
  const AccuracyRow& cold = find(rows, "clumps", "sor o2", "cold", 0);
  const AccuracyRow& direct = find(rows, "clumps", "direct o2", "", 0);
  const AccuracyRow& w1 = find(rows, "clumps", "sor o2", "warm", 1);
  const AccuracyRow& w5 = find(rows, "clumps", "sor o2", "warm", 5);
  const AccuracyRow& w15 = find(rows, "clumps", "sor o2", "warm", 15);
  EXPECT_NEAR(cold.err.phi_l2, direct.err.phi_l2, 1e-3 * direct.err.phi_l2);
  // Exactly the budget per harmonic (nphi / 2 + 1 harmonics), timed, on the same grid.
  const long harmonics = 256 / 2 + 1;
  ASSERT_EQ(w1.grid, cold.grid);
  EXPECT_EQ(w1.iterations, 1 * harmonics);
  EXPECT_EQ(w5.iterations, 5 * harmonics);
  EXPECT_EQ(w15.iterations, 15 * harmonics);
  for (const AccuracyRow* w : {&w1, &w5, &w15}) EXPECT_GT(w->solve_seconds, 0);
  // Fifteen sweeps after a 0.01 rad turn: within 2x of the cold solve's error (the discretisation
  // error of the turned disk); more sweeps never worse.
  EXPECT_LT(w15.err.phi_l2, 2 * cold.err.phi_l2);
  EXPECT_GT(w15.err.phi_l2, 0.5 * cold.err.phi_l2);
  EXPECT_LT(w15.err.g_p90, 2 * cold.err.g_p90);
  EXPECT_GE(w1.err.phi_l2, w5.err.phi_l2);
  EXPECT_GE(w5.err.phi_l2, w15.err.phi_l2);
  // The turn is real: one sweep has not yet removed the change (the stale potential's error, ~ 0.01 rad
  // times the azimuthal gradient, shows most in the force near the clumps).
  EXPECT_GT(w1.err.phi_l2, w15.err.phi_l2);
  EXPECT_GT(w1.err.g_p90, 1.2 * w15.err.g_p90);
  // The rows say what they are.
  const auto json = to_json(rows);
  int warm = 0;
  for (const auto& r : json)
    if (r["start"] == "warm") {
      ++warm;
      EXPECT_TRUE(r["budget"].is_number_integer());
    }
  EXPECT_EQ(warm, 3);
  EXPECT_TRUE(json[1]["start"].is_null());  // direct: no start
  EXPECT_EQ(method_label(w5), "sor o2 warm 5");
}

TEST(AccuracyWarm, AxisymmetricDiskWarmRowsEqualTheConvergedSolve) {
  // Turning an axisymmetric disk changes nothing: each warm solve starts converged and stays there.
  const auto rows = run_accuracy(warm_config({"maclaurin"}));
  const AccuracyRow& direct = find(rows, "maclaurin", "direct o2", "", 0);
  for (long b : {1, 5, 15}) {
    const AccuracyRow& w = find(rows, "maclaurin", "sor o2", "warm", b);
    EXPECT_NEAR(w.err.phi_l2, direct.err.phi_l2, 1e-6 * direct.err.phi_l2) << "budget " << b;
    EXPECT_NEAR(w.err.g_p90, direct.err.g_p90, 1e-6 * direct.err.g_p90) << "budget " << b;
  }
}

TEST(AccuracyWarm, BadBudgetsAreInputErrors) {
  AccuracyConfig cfg = warm_config({"clumps"});
  cfg.warm_iterations = {0};
  EXPECT_THROW(run_accuracy(cfg), InputError);
  cfg.warm_iterations = {1};
  cfg.warm_rotation = NAN;
  EXPECT_THROW(run_accuracy(cfg), InputError);
}

TEST(RotatedDisk, IsTheBaseTurnedWithItsPotentialAndForce) {
  const auto base = make_disk("clumps");
  const double a = 0.3, c = std::cos(a), s = std::sin(a);
  const auto turned = rotated_disk(*base, a);
  EXPECT_EQ(turned->name(), "clumps");
  EXPECT_EQ(turned->support_radius(), base->support_radius());
  for (const Vec2 p : {Vec2{0.45, 0.2}, Vec2{-0.3, 0.5}, Vec2{0.7, -0.1}}) {
    const double x = c * p.x - s * p.y, y = s * p.x + c * p.y;  // p turned forward
    EXPECT_DOUBLE_EQ(turned->sigma(x, y), base->sigma(p.x, p.y));
    EXPECT_NEAR(turned->phi(x, y), base->phi(p.x, p.y), 1e-14);
    const Vec2 g = base->accel(p.x, p.y), gt = turned->accel(x, y);
    EXPECT_NEAR(gt.x, c * g.x - s * g.y, 1e-13);
    EXPECT_NEAR(gt.y, s * g.x + c * g.y, 1e-13);
  }
  // Sector averages by shifted angles agree with a plain cubature of the turned density.
  const double exact = turned->sector_average(0.3, 0.5, 0.1, 0.4);
  EXPECT_NEAR(exact, turned->AnalyticDisk::sector_average(0.3, 0.5, 0.1, 0.4), 1e-10 * exact);
  // Mass is preserved: the turned rectangle average integrates the same density.
  EXPECT_NEAR(turned->cell_average(0.3, 0.5, 0.1, 0.3), turned->AnalyticDisk::cell_average(0.3, 0.5, 0.1, 0.3), 1e-12);
}

}  // namespace
}  // namespace diskgrav
