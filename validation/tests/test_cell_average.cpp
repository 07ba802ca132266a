// Tests of the analytic disks' cell averages against Taylor expansions, exact geometry, additivity,
// brute force and concurrency, and of the base class's default cubature.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "analytic_test_support.hpp"
#include "diskgrav/analytic_disk.hpp"

namespace diskgrav {
namespace {

using namespace test;

TEST(CellAverage, SmoothDiskAverageIsCentreValuePlusCurvatureOver24) {
  // mean = sigma + (hx^2 sigma_xx + hy^2 sigma_yy)/24 + h^4 (sigma_xxxx + sigma_yyyy)/1920
  //        + h^4 sigma_xxyy/576 + O(h^6), for the Gaussian s = 0.15.
  const auto disk = make_disk("gaussian");
  const double s = 0.15, x = 0.1, y = 0.05;
  auto g = [&](double u) { return std::exp(-u * u / (2 * s * s)); };
  auto g2 = [&](double u) { return g(u) * (u * u / std::pow(s, 4) - 1 / (s * s)); };
  auto g4 = [&](double u) { return g(u) * (std::pow(u, 4) / std::pow(s, 8) - 6 * u * u / std::pow(s, 6) + 3 / std::pow(s, 4)); };
  auto remainder = [&](double h) {
    const double avg = disk->cell_average(x - h / 2, x + h / 2, y - h / 2, y + h / 2);
    return avg - g(x) * g(y) - h * h * (g2(x) * g(y) + g(x) * g2(y)) / 24;
  };
  for (double h : {0.02, 0.01, 0.005}) {
    const double h4 = std::pow(h, 4) * ((g4(x) * g(y) + g(x) * g4(y)) / 1920 + g2(x) * g2(y) / 576);
    EXPECT_NEAR(remainder(h), h4, 0.05 * std::abs(h4)) << "h=" << h;
  }
  const double ratio = remainder(0.02) / remainder(0.01);
  EXPECT_GT(ratio, 15);
  EXPECT_LT(ratio, 17);
}

TEST(CellAverage, CellsCutByTheMaclaurinRimMatchAFineMidpointSum) {
  const auto disk = make_disk("maclaurin");
  for (auto c : {std::array{0.70, 0.71, 0.70, 0.71}, {0.995, 1.005, -0.005, 0.005}, {-0.2, -0.19, -0.985, -0.975}}) {
    const double exact = disk->cell_average(c[0], c[1], c[2], c[3]);
    const double m1 = midpoint_mean(*disk, c[0], c[1], c[2], c[3], 1000), m2 = midpoint_mean(*disk, c[0], c[1], c[2], c[3], 2000);
    // The midpoint sum's own error, estimated by its change from 1000^2 to 2000^2 subcells.
    EXPECT_NEAR(exact, m2, std::abs(m2 - m1)) << c[0] << "," << c[2];
    EXPECT_NEAR(exact, m2, 2e-6 * exact);
  }
}

TEST(CellAverage, UniformDiskAverageIsTheCoveredAreaFraction) {
  const auto disk = make_disk("uniform");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int cut = 0;
  for (int k = 0; k < 400; ++k) {
    const double h = std::pow(10.0, -3.3 + 3 * u(rng)), th = 2 * kPi * u(rng);
    const double r = 1 + (u(rng) - 0.5) * 2 * h;
    const double xa = r * std::cos(th) - h * u(rng), ya = r * std::sin(th) - h * u(rng);
    const double xb = xa + h * (0.5 + u(rng)), yb = ya + h * (0.5 + u(rng));
    const double exact = covered_area(1, xa, xb, ya, yb) / ((xb - xa) * (yb - ya));
    cut += exact > 0 && exact < 1;
    EXPECT_NEAR(disk->cell_average(xa, xb, ya, yb), exact, 1e-12) << xa << " " << xb << " " << ya << " " << yb;
  }
  EXPECT_GT(cut, 250);  // most cells do straddle the rim
  // Corners and edges exactly on or tangent to the rim.
  for (auto c : {std::array{0.9, 1.0, 0.0, 0.1}, {1.0, 1.1, -0.1, 0.0}, {0.95, 1.0, -0.05, 0.05}, {-0.05, 0.05, 0.95, 1.0}})
    EXPECT_NEAR(disk->cell_average(c[0], c[1], c[2], c[3]), covered_area(1, c[0], c[1], c[2], c[3]) / ((c[1] - c[0]) * (c[3] - c[2])), 1e-13);
}

TEST(CellAverage, IsAdditiveOverSubcellsAcrossRimsCuspsAndClumps) {
  // Splitting a cell changes where its edges cross the rims: the mean of the quarters' averages
  // checks the cut-cell integration against itself in different geometry.
  struct Case {
    const char* disk;
    double xa, xb, ya, yb;
  };
  for (const Case& c : {Case{"maclaurin", 0.69, 0.73, 0.69, 0.73}, Case{"maclaurin", 0.99, 1.01, -0.013, 0.007},
                        Case{"maclaurin32", 0.55, 0.62, 0.78, 0.85}, Case{"uniform", 0.6, 0.9, 0.6, 0.9},
                        Case{"exponential", -0.003, 0.005, -0.002, 0.006}, Case{"exponential", -0.3, 0.5, -0.2, 0.6},
                        Case{"paper-disk", 0.74, 0.76, 0.01, 0.03}, Case{"paper-disk", 1.1, 1.3, -0.1, 0.1},
                        Case{"paper-disk", 1.95, 2.05, 0.1, 0.2}, Case{"clumps", 0.0, 0.2, -0.7, -0.5},
                        Case{"clumps", 0.6, 1.1, -0.1, 0.4}, Case{"kuzmin", -0.1, 0.3, -0.2, 0.2},
                        Case{"gaussian", -0.2, 0.3, -0.1, 0.4}}) {
    const auto disk = make_disk(c.disk);
    const double xm = 0.5 * (c.xa + c.xb), ym = 0.5 * (c.ya + c.yb);
    const double whole = disk->cell_average(c.xa, c.xb, c.ya, c.yb);
    const double quarters = 0.25 * (disk->cell_average(c.xa, xm, c.ya, ym) + disk->cell_average(xm, c.xb, c.ya, ym) +
                                    disk->cell_average(c.xa, xm, ym, c.yb) + disk->cell_average(xm, c.xb, ym, c.yb));
    EXPECT_NEAR(whole, quarters, 1e-12 * std::abs(whole)) << c.disk << " " << c.xa << "," << c.ya;
  }
}

TEST(CellAverage, NarrowClumpInAWideCellMatchesTheGaussianIntegral) {
  // A 0.1-wide cell on the s = 0.04 clump, minus the base disk: erf products.
  const auto clumps = make_disk("clumps"), base = make_disk("maclaurin32");
  const double xa = 0.03, xb = 0.13, ya = -0.66, yb = -0.56;
  const double avg = clumps->cell_average(xa, xb, ya, yb) - base->cell_average(xa, xb, ya, yb);
  double exact = 0;
  for (const Clump& c : kClumps) {
    const double q = c.s * std::sqrt(2.0);
    exact += c.sigma0 * (kPi / 2) * c.s * c.s * (std::erf((xb - c.x) / q) - std::erf((xa - c.x) / q)) *
             (std::erf((yb - c.y) / q) - std::erf((ya - c.y) / q));
  }
  exact /= (xb - xa) * (yb - ya);
  EXPECT_NEAR(avg, exact, 1e-12 * exact);
}

TEST(CellAverage, CellOutsideACompactDiskAveragesToZero) {
  EXPECT_EQ(make_disk("maclaurin")->cell_average(1.1, 1.2, 0.0, 0.1), 0);
  EXPECT_EQ(make_disk("maclaurin32")->cell_average(-1.2, -0.8, 0.9, 1.0), 0);
  EXPECT_EQ(make_disk("uniform")->cell_average(1.0, 1.1, -0.05, 0.05), 0);  // touches the rim at one point
  EXPECT_EQ(make_disk("paper-disk")->cell_average(2.0, 2.5, 0.5, 1.0), 0);
  EXPECT_GT(make_disk("maclaurin")->cell_average(0.99, 1.1, -0.05, 0.05), 0);
}

TEST(CellAverage, ConcurrentCallsAgreeWithSerialOnes) {
  const auto disk = make_disk("paper-disk");
  const int n = 64;
  const double L = disk->extent(), h = 2 * L / n;
  auto cell = [&](int c) { return disk->cell_average(-L + (c % n) * h, -L + (c % n + 1) * h, -L + (c / n) * h, -L + (c / n + 1) * h); };
  std::vector<double> serial(n * n), parallel(n * n);
  for (int c = 0; c < n * n; ++c) serial[c] = cell(c);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int c = t; c < n * n; c += 4) parallel[c] = cell(c);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(serial, parallel);
}

// A disk that only knows sigma (no rims, no profile): averages come from AnalyticDisk's defaults.
class PlainGaussian : public AnalyticDisk {
 public:
  std::string name() const override { return "plain"; }
  double sigma(double x, double y) const override { return std::exp(-(x * x + y * y) / (2 * 0.1 * 0.1)); }
  double phi(double, double) const override { return 0; }
  Vec2 accel(double, double) const override { return {}; }
  double mass() const override { return 2 * kPi * 0.01; }
  double support_radius() const override { return kInf; }
  double extent() const override { return 1; }
  double mass_outside_extent() const override { return 0; }
  bool smooth() const override { return true; }
  std::string description() const override { return "plain"; }
};

TEST(CellAverage, BaseClassDefaultCubatureIntegratesASmoothDisk) {
  const PlainGaussian disk;
  const double q = 0.1 * std::sqrt(2.0);
  for (auto c : {std::array{-0.3, 0.4, -0.2, 0.5}, {0.01, 0.02, 0.03, 0.04}}) {
    const double exact = (kPi / 2) * 0.01 * (std::erf(c[1] / q) - std::erf(c[0] / q)) * (std::erf(c[3] / q) - std::erf(c[2] / q)) /
                         ((c[1] - c[0]) * (c[3] - c[2]));
    EXPECT_NEAR(disk.cell_average(c[0], c[1], c[2], c[3]), exact, 1e-12 * exact);
  }
  // Full annulus 0 < r < 0.2: int exp(-r^2/2s^2) r dr = s^2 (1 - e^-2), area-weighted.
  EXPECT_NEAR(disk.sector_average(0, 0.2, 0, 2 * kPi), 0.01 * (1 - std::exp(-2.0)) / (0.5 * 0.04), 1e-12);
  EXPECT_THROW((void)disk.phi3d(0, 0, 0.1), std::logic_error);
}

}  // namespace
}  // namespace diskgrav
