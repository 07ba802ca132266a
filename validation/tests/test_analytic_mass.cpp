// Tests of the analytic disks' masses against integrals of sigma, and of the mass the accuracy
// harness's square misses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analytic_test_support.hpp"
#include "diskgrav/analytic_disk.hpp"

namespace diskgrav {
namespace {

using namespace test;

TEST(AnalyticDiskMass, EqualsTheIntegralOfSigma) {
  for (const std::string name : {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "kuzmin"})
    EXPECT_NEAR(make_disk(name)->mass(), ring_mass(profile_of(name)), 1e-11) << name;
  // The paper disk: Maclaurin M = 0.5, R = 2 plus three cos^2 rings of amplitude 0.005, width 0.1.
  const RadialProfile base = maclaurin_profile(3 * 0.5 / (2 * kPi * 4), 2);
  auto bump = [](double r, double rk) {
    return std::abs(r - rk) < 0.05 ? 0.005 * std::pow(std::cos(kPi * (r - rk) / 0.1), 2) : 0.0;
  };
  const RadialProfile paper{[&](double r) { return base.sigma(r) + bump(r, 0.8) + bump(r, 1.2) + bump(r, 1.6); },
                            {0.75, 0.85, 1.15, 1.25, 1.55, 1.65, 2.0}, false};
  EXPECT_NEAR(make_disk("paper-disk")->mass(), ring_mass(paper), 1e-12);
  EXPECT_NEAR(ring_mass(base), 0.5, 1e-12);
  // The clumps, summed over a grid of cell averages (the Gaussians' tails outside it are < 1e-15).
  const auto clumps = make_disk("clumps");
  const int n = 50;
  const double L = clumps->extent(), h = 2 * L / n;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += clumps->cell_average(-L + i * h, -L + (i + 1) * h, -L + j * h, -L + (j + 1) * h);
  EXPECT_NEAR(sum * h * h, clumps->mass(), 1e-12);
}

TEST(AnalyticDiskMass, KuzminMassOutsideTheSquareIsItsSolidAngleDeficit) {
  const auto disk = make_disk("kuzmin");
  const double L = disk->extent(), a = 0.0625;
  // sigma = (M / 2 pi) d(solid angle)/dA seen from height a: a square of half-width L subtends
  // 4 atan(L^2 / (a sqrt(2 L^2 + a^2))).
  const double expected = (2 / kPi) * std::atan(a * std::sqrt(2 * L * L + a * a) / (L * L));
  EXPECT_NEAR(disk->mass_outside_extent(), expected, 1e-13);
  EXPECT_GT(expected, 0.04);
  EXPECT_LT(expected, 0.05);
  const double inside = disk->cell_average(-L, L, -L, L) * 4 * L * L;
  EXPECT_NEAR(disk->mass_outside_extent(), 1 - inside / disk->mass(), 1e-12);
}

TEST(AnalyticDiskMass, CompactDisksLoseNothingOutsideTheSquare) {
  for (const std::string name : {"maclaurin", "maclaurin32", "uniform", "paper-disk"})
    EXPECT_EQ(make_disk(name)->mass_outside_extent(), 0) << name;
  EXPECT_LT(make_disk("clumps")->mass_outside_extent(), 1e-15);
  EXPECT_LT(make_disk("gaussian")->mass_outside_extent(), 1e-13);
  // Freeman disk: the fraction beyond radius R is (1 + R/Rd) e^(-R/Rd); beyond the square's edge
  // R(theta) = L / max(|cos|, |sin|), averaged over theta (eight symmetric octants).
  const double L = 1.25, Rd = 0.0625;
  auto beyond = [&](double th) {
    const double u = L / std::cos(th) / Rd;
    return (1 + u) * std::exp(-u);
  };
  const double expected = 8 * tanh_sinh(beyond, 0, kPi / 4) / (2 * kPi);
  EXPECT_NEAR(make_disk("exponential")->mass_outside_extent(), expected, 1e-10 * expected);
  EXPECT_LT(expected, 21 * std::exp(-20.0));  // less than beyond the inscribed circle
}

}  // namespace
}  // namespace diskgrav
