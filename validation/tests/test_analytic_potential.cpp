// Tests of the analytic disks' potentials against independent calculations: ring quadratures of
// -int sigma / |x - x'|, closed forms at the centre and the rim, differences of the potential for the
// acceleration, the far field, and Kuzmin's 3D potential against Laplace's equation and the jump
// condition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "analytic_test_support.hpp"
#include "diskgrav/analytic_disk.hpp"

namespace diskgrav {
namespace {

using namespace test;

TEST(AnalyticDiskPotential, MatchesRingQuadratureInsideAndOutside) {
  for (const std::string name : {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "kuzmin"}) {
    const auto disk = make_disk(name);
    const RadialProfile p = profile_of(name);
    for (double R : {0.0, 0.04, 0.3, 0.75, 0.999, 1.1, 1.7, 4.0}) {
      const double ref = ring_potential(p, R);
      const double th = 0.3 + R;  // any direction: the disks are axisymmetric
      EXPECT_NEAR(disk->phi(R * std::cos(th), R * std::sin(th)), ref, 1e-10 * std::abs(ref)) << name << " R=" << R;
    }
  }
}

TEST(AnalyticDiskPotential, ClumpsAreTheSumOfTheirComponentsRingPotentials) {
  const auto disk = make_disk("clumps");
  for (auto [x, y] : {std::pair{0.2, 0.1}, {0.45, 0.21}, {-0.3, 0.45}, {0.1, -0.6}, {1.3, -0.4}, {-2.0, 1.0}}) {
    const double ref = clumps_ring_potential(x, y);
    EXPECT_NEAR(disk->phi(x, y), ref, 1e-10 * std::abs(ref)) << x << "," << y;
  }
}

TEST(AnalyticDiskPotential, MaclaurinInteriorIsTheQuadraticAndContinuousAtTheRim) {
  const auto disk = make_disk("maclaurin");
  for (double R : {0.0, 0.5, 0.9})
    EXPECT_NEAR(disk->phi(R, 0), -(kPi * kPi / 4) * (2 - R * R), 1e-14);
  EXPECT_NEAR(disk->phi(1 - 1e-9, 0), disk->phi(1 + 1e-9, 0), 1e-8);
  EXPECT_NEAR(disk->accel(1 - 1e-9, 0).x, disk->accel(1 + 1e-9, 0).x, 1e-3);  // g continuous, kinked
}

TEST(AnalyticDiskPotential, ExponentialDiskCentreIsMinusTwoPiSigma0Rd) {
  const auto disk = make_disk("exponential");
  EXPECT_NEAR(disk->phi(0, 0), -2 * kPi * 0.0625, 1e-15);
  EXPECT_NEAR(disk->phi(1e-9, 0), -2 * kPi * 0.0625, 1e-7);
  EXPECT_EQ(disk->accel(0, 0).x, 0);
}

TEST(AnalyticDiskPotential, UniformDiskRimIsFiniteWithLogSingularForce) {
  const auto disk = make_disk("uniform");
  EXPECT_NEAR(disk->phi(1, 0), -4, 1e-14);  // -4 sigma0 a E(1)
  EXPECT_GT(-disk->accel(1 - 1e-8, 0).x, -disk->accel(1 - 1e-4, 0).x + 5);  // grows like -log|R - a|
  const Vec2 at_rim = disk->accel(0, 1);  // infinite towards the centre, no NaN across the axis
  EXPECT_EQ(at_rim.x, 0);
  EXPECT_EQ(at_rim.y, -kInf);
}

TEST(AnalyticDiskPotential, AccelerationIsMinusGradientOfPhi) {
  const std::vector<std::pair<double, double>> points = {{0.3, 0.1}, {-0.5, 0.4}, {0.05, -0.03}, {1.2, 0.7}, {-2.5, -1}};
  for (const std::string& name : disks_with_potential()) {
    const auto disk = make_disk(name);
    for (auto [x, y] : points) {
      // Fourth-order centred differences: truncation ~(h/L)^4, rounding ~1e-16 Phi / (h g).
      const double h = 1e-4 * std::max(0.05, std::hypot(x, y));
      auto d = [&](double ex, double ey) {
        return (-disk->phi(x + 2 * ex, y + 2 * ey) + 8 * disk->phi(x + ex, y + ey) - 8 * disk->phi(x - ex, y - ey) +
                disk->phi(x - 2 * ex, y - 2 * ey)) / (12 * h);
      };
      const double gx = -d(h, 0), gy = -d(0, h);
      const Vec2 g = disk->accel(x, y);
      const double tol = 1e-8 * std::hypot(g.x, g.y);
      EXPECT_NEAR(g.x, gx, tol) << name << " at " << x << "," << y;
      EXPECT_NEAR(g.y, gy, tol) << name << " at " << x << "," << y;
    }
  }
}

TEST(AnalyticDiskPotential, FarFieldIsThatOfAPointMass) {
  for (const std::string& name : disks_with_potential()) {
    const auto disk = make_disk(name);
    const double R = 50 * disk->extent(), M = disk->mass();
    const double x = R * std::cos(0.4), y = R * std::sin(0.4);
    EXPECT_NEAR(disk->phi(x, y), -M / R, 1e-3 * M / R) << name;
    const Vec2 g = disk->accel(x, y);
    EXPECT_NEAR(-(g.x * x + g.y * y) / R, M / (R * R), 1e-3 * M / (R * R)) << name;
  }
}

// ---- Kuzmin's 3D potential -----------------------------------------------------------------------

TEST(KuzminPhi3d, EqualsPhiInThePlaneAndIsHarmonicAboveIt) {
  const auto disk = make_disk("kuzmin");
  for (auto [x, y] : {std::pair{0.0, 0.0}, {0.1, 0.05}, {0.7, -0.4}}) EXPECT_DOUBLE_EQ(disk->phi3d(x, y, 0), disk->phi(x, y));
  const double h = 1e-4;
  for (auto [x, y, z] : {std::tuple{0.05, 0.02, 0.03}, {0.3, -0.2, 0.1}, {-0.6, 0.5, -0.2}}) {
    auto f = [&](double dx, double dy, double dz) { return disk->phi3d(x + dx, y + dy, z + dz); };
    const double c = f(0, 0, 0);
    const double dxx = f(h, 0, 0) - 2 * c + f(-h, 0, 0), dyy = f(0, h, 0) - 2 * c + f(0, -h, 0);
    const double dzz = f(0, 0, h) - 2 * c + f(0, 0, -h);
    EXPECT_NEAR(dxx + dyy + dzz, 0, 1e-5 * (std::abs(dxx) + std::abs(dyy) + std::abs(dzz))) << x << "," << y << "," << z;
  }
}

TEST(KuzminPhi3d, VerticalFieldJumpsByTwoPiSigma) {
  const auto disk = make_disk("kuzmin");
  const double h = 1e-5;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {0.05, 0.05}, {0.5, -0.3}}) {
    const double dphi_dz = (-3 * disk->phi3d(x, y, 0) + 4 * disk->phi3d(x, y, h) - disk->phi3d(x, y, 2 * h)) / (2 * h);
    const double expected = 2 * kPi * disk->sigma(x, y);
    EXPECT_NEAR(dphi_dz, expected, 1e-6 * expected) << x << "," << y;
    EXPECT_DOUBLE_EQ(disk->phi3d(x, y, -0.01), disk->phi3d(x, y, 0.01));  // symmetric about the plane
  }
}

TEST(AnalyticDiskPotential, UnavailablePotentialsThrowLogicError) {
  for (const std::string name : {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "clumps"})
    EXPECT_THROW((void)make_disk(name)->phi3d(0.1, 0.1, 0.1), std::logic_error) << name;
  const auto paper = make_disk("paper-disk");
  EXPECT_FALSE(paper->has_potential());
  EXPECT_THROW((void)paper->phi(0.1, 0.2), std::logic_error);
  EXPECT_THROW((void)paper->accel(0.1, 0.2), std::logic_error);
  try {
    (void)make_disk("gaussian")->phi3d(0, 0, 1);
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("phi3d not available for gaussian"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diskgrav
