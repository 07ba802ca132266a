// Tests of the analytic disks against independent calculations: their potentials against ring
// quadratures of -int sigma / |x - x'|, accelerations against differences of the potential, masses
// against integrals of sigma, Kuzmin's 3D potential against Laplace's equation and the jump
// condition, and cell and sector averages against Taylor expansions, exact geometry and brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Independent numerics ------------------------------------------------------------------------

// Tanh-sinh quadrature on [a, b] (levels doubled until two agree to tol): insensitive to algebraic
// and logarithmic singularities at the ends. f receives the node; nodes near an end are formed from
// their distance to it, so a singular end is approached without cancellation.
double tanh_sinh(const std::function<double(double)>& f, double a, double b, double tol = 1e-13) {
  if (!(b > a)) return 0;
  const double half = 0.5 * (b - a);
  auto term = [&](double t) {
    const double u = 0.5 * kPi * std::sinh(t), ch = std::cosh(u);
    const double w = half * 0.5 * kPi * std::cosh(t) / (ch * ch);
    if (!(w > 0)) return 0.0;
    const double e = std::exp(-2 * std::abs(u)), d = (b - a) * e / (1 + e);  // distance to the nearer end
    return w * f(t > 0 ? b - d : a + d);
  };
  constexpr double tmax = 3.5;
  double h = 0.5, sum = term(0);
  for (double t = h; t <= tmax; t += h) sum += term(t) + term(-t);
  double prev = sum * h;
  for (int level = 1; level <= 12; ++level) {
    h /= 2;
    for (double t = h; t <= tmax; t += 2 * h) sum += term(t) + term(-t);
    const double now = sum * h;
    if (level >= 3 && std::abs(now - prev) <= tol * std::abs(now)) return now;
    prev = now;
  }
  return prev;
}

// int_0^inf f over the pieces between sorted breaks (the last piece [b_n, inf) mapped by R = b_n / u).
double integrate_radially(const std::function<double(double)>& f, std::vector<double> breaks, bool infinite) {
  std::sort(breaks.begin(), breaks.end());
  double sum = 0, lo = 0;
  for (double b : breaks) {
    sum += tanh_sinh(f, lo, b);
    lo = b;
  }
  if (infinite) sum += tanh_sinh([&](double u) { return f(lo / u) * lo / (u * u); }, 0, 1);
  return sum;
}

// An axisymmetric disk as the test knows it, written independently of the library.
struct RadialProfile {
  std::function<double(double)> sigma;
  std::vector<double> breaks;  // radii where sigma is not smooth or changes scale
  bool infinite;
};

RadialProfile maclaurin_profile(double sigma0, double a) {
  return {[=](double r) { return r < a ? sigma0 * std::sqrt(1 - r * r / (a * a)) : 0.0; }, {a}, false};
}
RadialProfile maclaurin32_profile(double sigma0, double a) {
  return {[=](double r) { return r < a ? sigma0 * std::pow(1 - r * r / (a * a), 1.5) : 0.0; }, {a}, false};
}
RadialProfile gaussian_profile(double sigma0, double s) {
  return {[=](double r) { return sigma0 * std::exp(-r * r / (2 * s * s)); }, {2 * s, 4 * s, 8 * s, 16 * s}, true};
}

RadialProfile profile_of(const std::string& name) {
  if (name == "maclaurin") return maclaurin_profile(1, 1);
  if (name == "maclaurin32") return maclaurin32_profile(1, 1);
  if (name == "uniform") return {[](double r) { return r < 1 ? 1.0 : 0.0; }, {1}, false};
  if (name == "gaussian") return gaussian_profile(1, 0.15);
  if (name == "exponential")
    return {[](double r) { return std::exp(-r / 0.0625); }, {0.125, 0.25, 0.5, 1, 2}, true};
  if (name == "kuzmin")
    return {[](double r) { return 0.0625 / (2 * kPi * std::pow(r * r + 0.0625 * 0.0625, 1.5)); },
            {0.0625, 0.25, 1, 4}, true};
  throw std::logic_error("no profile for " + name);
}

// Phi(R) = -int_0^inf sigma(R') R' dR' int_0^2pi dphi / |x - x'| = -4 int sigma(R') R' K(k)/(R + R') dR',
// k = 2 sqrt(R R') / (R + R'): the log singularity of K at R' = R sits at a break.
double ring_potential(const RadialProfile& p, double R) {
  if (R == 0) return -2 * kPi * integrate_radially(p.sigma, p.breaks, p.infinite);
  auto f = [&](double rp) {
    // K from the complementary modulus k' = |R - R'| / (R + R'), which stays accurate next to the
    // singularity: std::comp_ellint_1 where k is well away from 1, K ~ ln(4/k') + (k'^2/4)(ln(4/k') - 1) where not.
    const double s = R + rp, kc = std::abs(R - rp) / s;
    if (kc == 0) return 0.0;
    const double K = kc < 1e-3 ? std::log(4 / kc) + 0.25 * kc * kc * (std::log(4 / kc) - 1)
                               : std::comp_ellint_1(std::sqrt((1 - kc) * (1 + kc)));
    return 4 * p.sigma(rp) * rp * K / s;
  };
  std::vector<double> breaks = p.breaks;
  breaks.push_back(R);
  if (!p.infinite) breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [&](double b) { return b > p.breaks.back(); }), breaks.end());
  return -integrate_radially(f, breaks, p.infinite);
}

double ring_mass(const RadialProfile& p) {
  return 2 * kPi * integrate_radially([&](double r) { return p.sigma(r) * r; }, p.breaks, p.infinite);
}

// The clumps as the test knows them: maclaurin32 plus Gaussians (x, y, s, sigma0).
struct Clump {
  double x, y, s, sigma0;
};
constexpr Clump kClumps[] = {{0.45, 0.20, 0.05, 3.0}, {-0.30, 0.50, 0.08, 2.0}, {0.10, -0.60, 0.04, 4.0}};

double clumps_ring_potential(double x, double y) {
  double phi = ring_potential(maclaurin32_profile(1, 1), std::hypot(x, y));
  for (const Clump& c : kClumps) phi += ring_potential(gaussian_profile(c.sigma0, c.s), std::hypot(x - c.x, y - c.y));
  return phi;
}

// Area of the disk x^2 + y^2 < a^2 inside [xa, xb] x [ya, yb]: the integral over x of the chord
// clamp(s, ya, yb) - clamp(-s, ya, yb), s = sqrt(a^2 - x^2), piecewise exact (chord pieces by
// F(r) - F(l) of F = (x s + a^2 asin(x/a))/2 written without cancellation).
double covered_area(double a, double xa, double xb, double ya, double yb) {
  auto s_of = [&](double x) { return std::sqrt(std::max(0.0, (a - x) * (a + x))); };
  auto arc = [&](double l, double r) {  // int_l^r s(x) dx
    const double sl = s_of(l), sr = s_of(r), d = r - l;
    const double xs = d * (sl - r * (r + l) / (sr + sl));       // r s_r - l s_l
    const double sn = d * (sl + l * (r + l) / (sr + sl));       // r s_l - l s_r
    return 0.5 * xs + 0.5 * a * a * std::atan2(sn, sr * sl + r * l);
  };
  auto clamp_integral = [&](double sign) {  // int clamp(sign s(x), ya, yb) dx over [xa, xb]
    std::vector<double> pts = {xa, xb};
    for (double y : {ya, yb}) {
      if (sign * y > 0 && std::abs(y) <= a) {
        const double x = std::sqrt((a - std::abs(y)) * (a + std::abs(y)));
        pts.push_back(x);
        pts.push_back(-x);
      }
    }
    pts.push_back(a);
    pts.push_back(-a);
    std::sort(pts.begin(), pts.end());
    double sum = 0;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const double l = std::max(pts[i], xa), r = std::min(pts[i + 1], xb);
      if (!(r > l)) continue;
      const double m = 0.5 * (l + r), v = sign * s_of(m);
      if (v <= ya) sum += ya * (r - l);
      else if (v >= yb) sum += yb * (r - l);
      else if (std::abs(m) >= a) sum += 0;  // outside the disk s = 0, and 0 lies inside (ya, yb)
      else sum += sign * arc(l, r);
    }
    return sum;
  };
  return clamp_integral(1) - clamp_integral(-1);
}

// Mean of sigma over a cell by an n x n midpoint sum.
double midpoint_mean(const AnalyticDisk& d, double xa, double xb, double ya, double yb, int n) {
  const double hx = (xb - xa) / n, hy = (yb - ya) / n;
  long double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += d.sigma(xa + (i + 0.5) * hx, ya + (j + 0.5) * hy);
  return static_cast<double>(sum / (static_cast<long double>(n) * n));
}

std::vector<std::string> disks_with_potential() {
  return {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "kuzmin", "clumps"};
}

// ---- Potentials ----------------------------------------------------------------------------------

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

// ---- Masses --------------------------------------------------------------------------------------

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

// ---- Cell averages -------------------------------------------------------------------------------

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

// ---- Sector averages -----------------------------------------------------------------------------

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

// ---- The default cubature of the base class ------------------------------------------------------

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

// ---- The catalogue -------------------------------------------------------------------------------

TEST(DiskCatalogue, EveryNameBuildsWithItsCanonicalParameters) {
  const std::vector<std::string> names = disk_names();
  EXPECT_EQ(names.size(), 8u);
  for (const std::string& n : names) {
    const auto d = make_disk(n);
    EXPECT_EQ(d->name(), n);
    EXPECT_FALSE(d->description().empty());
    EXPECT_GT(d->mass(), 0);
  }
  EXPECT_EQ(make_disk("gaussian")->extent(), 1.2);
  EXPECT_EQ(make_disk("paper-disk")->extent(), 2.5);
  EXPECT_EQ(make_disk("kuzmin")->extent(), 1.25);
  EXPECT_EQ(make_disk("gaussian")->description(), "gaussian s=0.15 sigma0=1 (smooth)");
  for (const std::string n : {"gaussian", "kuzmin"}) EXPECT_TRUE(make_disk(n)->smooth()) << n;
  for (const std::string n : {"maclaurin", "maclaurin32", "uniform", "exponential", "clumps", "paper-disk"})
    EXPECT_FALSE(make_disk(n)->smooth()) << n;
  EXPECT_EQ(make_disk("maclaurin")->support_radius(), 1);
  EXPECT_EQ(make_disk("paper-disk")->support_radius(), 2);
  EXPECT_EQ(make_disk("kuzmin")->support_radius(), kInf);
  EXPECT_EQ(make_disk("clumps")->support_radius(), kInf);  // Gaussian clumps reach everywhere
  EXPECT_NEAR(make_disk("maclaurin")->mass(), 2 * kPi / 3, 1e-15);
  double clumps = 2 * kPi / 5;
  for (const Clump& c : kClumps) clumps += 2 * kPi * c.s * c.s * c.sigma0;
  EXPECT_NEAR(make_disk("clumps")->mass(), clumps, 1e-14);
  EXPECT_NEAR(make_disk("clumps")->sigma(0.45, 0.2), std::pow(1 - 0.45 * 0.45 - 0.04, 1.5) + 3 +
                                                         2 * std::exp(-(0.75 * 0.75 + 0.09) / (2 * 0.0064)) +
                                                         4 * std::exp(-(0.35 * 0.35 + 0.64) / (2 * 0.0016)),
              1e-14);
}

TEST(DiskCatalogue, UnknownNameThrowsInputErrorListingTheKnownNames) {
  try {
    (void)make_disk("maclaurin64");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("maclaurin64"), std::string::npos) << what;
    for (const std::string& n : disk_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace diskgrav
