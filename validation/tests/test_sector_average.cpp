// Tests of the analytic disks' sector averages against exact geometry, enclosed masses and a tensor
// Gauss rule in radius and angle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "analytic_test_support.hpp"
#include "diskgrav/analytic_disk.hpp"

namespace diskgrav {
namespace {

using namespace test;

TEST(SectorAverage, UniformDiskGivesSigma0InsideAndTheCoveredFractionAcrossTheRim) {
  const auto disk = make_disk("uniform");
  EXPECT_NEAR(disk->sector_average(0.0, 0.02, 0.0, 0.1), 1, 1e-15);
  EXPECT_NEAR(disk->sector_average(0.5, 0.52, -3.0, -2.9), 1, 1e-15);
  for (auto [ra, rb] : {std::pair{0.99, 1.01}, {0.999, 1.3}, {0.2, 1.000001}}) {
    const double fraction = (1 - ra * ra) / (rb * rb - ra * ra);
    EXPECT_NEAR(disk->sector_average(ra, rb, 1.0, 1.05), fraction, 1e-13 * fraction) << ra << "-" << rb;
  }
  EXPECT_EQ(disk->sector_average(1.0, 1.1, 0.0, 0.1), 0);
}

TEST(SectorAverage, MaclaurinRingIsItsEnclosedMassDifference) {
  // int_ra^rb sqrt(1 - r^2) r dr = ((1 - ra^2)^(3/2) - (1 - rb^2)^(3/2)) / 3.
  const auto disk = make_disk("maclaurin");
  for (auto [ra, rb] : {std::pair{0.0, 0.01}, {0.3, 0.31}, {0.98, 0.99}, {0.995, 1.02}}) {
    const double ring = (std::pow(1 - ra * ra, 1.5) - std::pow(std::max(0.0, 1 - rb * rb), 1.5)) / 3;
    const double expected = ring / (0.5 * (rb * rb - ra * ra));
    EXPECT_NEAR(disk->sector_average(ra, rb, 0.2, 0.25), expected, 1e-13 * expected) << ra;
  }
}

TEST(SectorAverage, OffCentreClumpMatchesTensorGaussInRadiusAndAngle) {
  const auto disk = make_disk("clumps");
  // A sector around the s = 0.05 clump at (0.45, 0.2); the reference is a 40 x 40 Gauss rule on
  // each of 8 x 8 sub-sectors (independent of the library's rule choice).
  const double rc = std::hypot(0.45, 0.2), pc = std::atan2(0.2, 0.45);
  const double ra = rc - 0.06, rb = rc + 0.05, pa = pc - 0.1, pb = pc + 0.12;
  auto sigma = [&](double r, double p) {
    const double x = r * std::cos(p), y = r * std::sin(p);
    double s = std::pow(std::max(0.0, 1 - x * x - y * y), 1.5);
    for (const Clump& c : kClumps) s += c.sigma0 * std::exp(-(std::pow(x - c.x, 2) + std::pow(y - c.y, 2)) / (2 * c.s * c.s));
    return s;
  };
  std::vector<double> gx(40), gw(40);
  for (int i = 0; i < 40; ++i) {  // Gauss–Legendre nodes by Newton's method
    double z = std::cos(kPi * (i + 0.75) / 40.5), p0 = 0, p1 = 0, dp = 0;
    for (int it = 0; it < 50; ++it) {
      p0 = 1, p1 = z;
      for (int j = 2; j <= 40; ++j) std::tie(p0, p1) = std::pair{p1, ((2 * j - 1) * z * p1 - (j - 1) * p0) / j};
      dp = 40 * (z * p1 - p0) / (z * z - 1);
      z -= p1 / dp;
    }
    gx[i] = z;
    gw[i] = 2 / ((1 - z * z) * dp * dp);
  }
  double sum = 0;
  const int m = 8;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const double r0 = ra + a * (rb - ra) / m, r1 = r0 + (rb - ra) / m, p0 = pa + b * (pb - pa) / m, p1 = p0 + (pb - pa) / m;
      for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) {
          const double r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * gx[i], p = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * gx[j];
          sum += 0.25 * (r1 - r0) * (p1 - p0) * gw[i] * gw[j] * sigma(r, p) * r;
        }
    }
  const double expected = sum / (0.5 * (pb - pa) * (rb * rb - ra * ra));
  EXPECT_NEAR(disk->sector_average(ra, rb, pa, pb), expected, 1e-12 * expected);
}

}  // namespace
}  // namespace diskgrav
