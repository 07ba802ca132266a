// The independent numerics of the analytic-disk tests (analytic_test_support.hpp).
#include "analytic_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diskgrav::test {

// Tanh-sinh quadrature on [a, b] (levels doubled until two agree to tol): insensitive to algebraic
// and logarithmic singularities at the ends. f receives the node; nodes near an end are formed from
// their distance to it, so a singular end is approached without cancellation.
double tanh_sinh(const std::function<double(double)>& f, double a, double b, double tol) {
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
}  // namespace diskgrav::test
