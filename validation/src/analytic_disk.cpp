// The analytic thin disks (G = 1): radial profiles with their exact in-plane potentials, the named
// disks built from them (docs/analytic-disks.md), and exact cell and sector averages of sigma.
//
// Every named disk is a sum of axisymmetric profiles, each about its own centre. That is what makes
// the averages exact: for a radial profile with enclosed mass S(r) = int_0^r sigma s ds (per 2 pi),
// div(S(rho) rho_vec / rho^2) = sigma, so by Green's theorem a cell's integral of sigma is a line
// integral of S(rho)/rho^2 (rho_vec . n) over the cell's four edges. S is one order smoother than
// sigma, and along an edge the places where it is not analytic (where the edge crosses a rim, the
// foot of the perpendicular from the centre) are known in closed form, so a graded Gauss rule with a
// substitution at the crossings integrates it to rounding error. Cells far from any rim or cusp use
// a plain tensor Gauss–Legendre rule on sigma instead, with the order chosen from the distance to
// the nearest singularity (the Bernstein-ellipse bound).
#include "diskgrav/analytic_disk.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------------
// Gauss–Legendre rules on [-1, 1], computed once (thread-safe static initialisation).

struct GaussRule {
  int n = 0;
  std::array<double, 16> x{}, w{};
};

// Newton's iteration on the Legendre recurrence; nodes and weights to rounding error.
GaussRule make_gauss_rule(int n) {
  GaussRule r;
  r.n = n;
  for (int i = 0; i < n / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double p1 = 0, dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1;
      p1 = z;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2 * j - 1) * z * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-17) break;
    }
    r.x[i] = -z;
    r.x[n - 1 - i] = z;
    r.w[i] = r.w[n - 1 - i] = 2 / ((1 - z * z) * dp * dp);
  }
  return r;
}

const GaussRule& gauss_rule(int n) {
  static const std::array<GaussRule, 17> rules = [] {
    std::array<GaussRule, 17> r{};
    for (int k : {4, 6, 8, 16}) r[k] = make_gauss_rule(k);
    return r;
  }();
  return rules[n];
}

// ------------------------------------------------------------------------------------------------
// Special functions shared by the profiles.

// x - sin x without cancellation (the ring bump's enclosed mass near its edges).
double x_minus_sin(double x) {
  if (std::abs(x) > 1) return x - std::sin(x);
  double term = x * x * x / 6, sum = 0;
  for (int k = 1; k < 30 && std::abs(term) > 1e-18 * std::abs(sum); ++k) {
    sum += term;
    term *= -x * x / ((2 * k + 2) * (2 * k + 3));
  }
  return sum;
}

// sum_{n>=0} d_n c(n) t^(2n+p), d_n = (2n)!/(4^n n!^2) = the coefficients of 1/sqrt(1-t^2): the
// small-t forms of the Maclaurin exteriors, whose closed forms cancel there. Converges for t < 1;
// used for t < 1/2 (about 25 terms).
template <class Coeff>
double dn_series(double t, int p, Coeff c) {
  const double t2 = t * t;
  double d = 1, tp = std::pow(t, p), sum = 0;
  for (int n = 0; n < 200; ++n) {
    const double term = d * c(n) * tp;
    sum += term;
    if (term < 1e-17 * sum) break;
    d *= (2.0 * n + 1) / (2.0 * n + 2);
    tp *= t2;
  }
  return sum;
}

// Complete elliptic integrals K(k) and K(k) - E(k) (modulus k, 0 <= k < 1) by the arithmetic-
// geometric mean: K = pi / (2 a_N), K - E = K sum_n 2^(n-1) c_n^2 with c_0 = k and
// c_{n+1} = c_n^2 / (4 a_{n+1}). Every term is positive, so K - E keeps full relative precision
// for small k (where E is within k^2 of K). Five or six iterations.
struct Elliptic {
  double K, K_minus_E;
};
Elliptic elliptic_k_kme(double k) {
  double a = 1, b = std::sqrt((1 - k) * (1 + k)), c = k, pow2 = 0.5, sum = 0.5 * k * k;
  for (int it = 0; it < 40; ++it) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    c = c * c / (4 * an);
    a = an;
    pow2 *= 2;
    sum += pow2 * c * c;
    if (c < 1e-17 * a) break;
  }
  const double K = kPi / (2 * a);
  return {K, K * sum};
}

// Exponentially scaled modified Bessel functions of the first kind: e^-y I0(y), e^-y I1(y) and
// e^-y (I0(y) - I1(y)), for y >= 0. Power series (positive terms) up to y = 20, the Hankel
// asymptotic series beyond (truncation error ~ e^-2y < 1e-17); the difference is summed term by
// term so it keeps its precision where I0 and I1 agree to many digits. Never overflows.
struct ScaledI {
  double i0, i1, i0_minus_i1;
};
ScaledI scaled_bessel_i(double y) {
  if (y <= 20) {
    const double q = 0.25 * y * y;
    double t = 1, s0 = 1, s1 = 1;  // I0 = sum t_k, I1 = (y/2) sum t_k / (k + 1), t_k = q^k / k!^2
    for (int k = 1; k < 200; ++k) {
      t *= q / (double(k) * k);
      s0 += t;
      s1 += t / (k + 1);
      if (t < 1e-17 * s0) break;
    }
    const double e = std::exp(-y), i0 = s0 * e, i1 = 0.5 * y * s1 * e;
    return {i0, i1, i0 - i1};
  }
  // e^-y I_nu(y) ~ (2 pi y)^(-1/2) sum_k t_k(nu), t_k = t_{k-1} ((2k-1)^2 - 4 nu^2) / (8 k y).
  double t0 = 1, t1 = 1, s0 = 1, s1 = 1, sd = 0;
  for (int k = 1; k < 60; ++k) {
    const double m = (2.0 * k - 1) * (2.0 * k - 1);
    t0 *= m / (8 * k * y);
    t1 *= (m - 4) / (8 * k * y);
    s0 += t0;
    s1 += t1;
    sd += t0 - t1;
    if (std::abs(t0) < 1e-17 * s0) break;
  }
  const double pre = 1 / std::sqrt(2 * kPi * y);
  return {pre * s0, pre * s1, pre * sd};
}

// The exponential disk's Bessel combinations A(y) = y [I0 K1 - I1 K0] and B(y) = y [I0 K0 - I1 K1]
// (Binney & Tremaine eq. 2.164-2.165), for 0 <= y <= 20.
// K for y < 2: the ascending series (A&S 9.6.13, 9.6.11), written for y K1 so y -> 0 is exact.
// K for y >= 2: e^y K0 = sqrt(2/y) int_0^inf e^-v^2 / sqrt(1 + v^2/(2y)) dv and
//               e^y K1 = sqrt(2/y) int_0^inf e^-v^2 (1 + v^2/y) / sqrt(1 + v^2/(2y)) dv
// (v = sqrt(2y) sinh(t/2) in K_nu = int e^{-y cosh t} cosh(nu t) dt): a Gaussian integrand,
// analytic in a strip of half-width sqrt(2y), so the trapezoid rule with step 1/4 is exact to
// ~1e-17.
struct BesselAB {
  double A, B;
};
BesselAB exponential_disk_bessel(double y) {
  if (y == 0) return {1, 0};
  if (y < 2) {
    constexpr double gamma = 0.57721566490153286061;
    const double q = 0.25 * y * y, lg = std::log(0.5 * y) + gamma;
    // I0 = sum t_k, I1 = (y/2) sum t_k/(k+1); K0 = -lg I0 + sum H_k t_k;
    // y K1 = 1 + y (lg - gamma) I1 - (y^2/4) sum (psi(k+1) + psi(k+2)) t_k / (k+1),
    // psi(k+1) = H_k - gamma.
    double t = 1, H = 0, i0 = 1, i1 = 1, k0 = 0, k1 = (-gamma + (1 - gamma));
    for (int k = 1; k < 100; ++k) {
      t *= q / (double(k) * k);
      H += 1.0 / k;
      i0 += t;
      i1 += t / (k + 1);
      k0 += H * t;
      k1 += ((H - gamma) + (H + 1.0 / (k + 1) - gamma)) * t / (k + 1);
      if (t < 1e-18) break;
    }
    i1 *= 0.5 * y;
    k0 += -lg * i0;
    const double yk1 = 1 + y * (lg - gamma) * i1 - q * k1;
    return {i0 * yk1 - y * i1 * k0, y * i0 * k0 - i1 * yk1};
  }
  static const auto table = [] {  // e^{-v_j^2} at v_j = j/4 (trapezoid weights folded in below)
    std::array<double, 28> e{};
    for (int j = 0; j < 28; ++j) e[j] = std::exp(-(j * 0.25) * (j * 0.25));
    return e;
  }();
  double s0 = 0.5 * table[0], s1 = 0.5 * table[0];
  for (int j = 1; j < 28; ++j) {
    const double v2 = (j * 0.25) * (j * 0.25), g = table[j] / std::sqrt(1 + v2 / (2 * y));
    s0 += g;
    s1 += g * (1 + v2 / y);
  }
  const double pre = 0.25 * std::sqrt(2 / y), k0e = pre * s0, k1e = pre * s1;
  const ScaledI I = scaled_bessel_i(y);
  return {y * (I.i0 * k1e - I.i1 * k0e), y * (I.i0 * k0e - I.i1 * k1e)};
}

// ------------------------------------------------------------------------------------------------
// Radial profiles: sigma, enclosed and outer mass, potential, and what the cubature must know.

class Profile {
 public:
  virtual ~Profile() = default;
  virtual double sigma(double r2) const = 0;  // sigma at squared radius r2
  virtual double inner(double r2) const = 0;  // S(r) = int_0^r sigma s ds, accurate where small
  virtual double outer(double r2) const = 0;  // T(r) = int_r^inf sigma s ds, accurate where small
  virtual double total() const = 0;           // int_0^inf sigma s ds = mass / (2 pi)
  virtual bool has_potential() const { return true; }
  virtual double phi(double r) const = 0;
  virtual double dphi_dr(double r) const = 0;
  virtual bool has_phi3d() const { return false; }
  virtual double phi3d(double, double) const { throw std::logic_error("phi3d not available"); }
  virtual std::string describe() const = 0;
  // sum_j wy_j sum_i wx_i sigma(dx_i^2 + dy_j^2): the tensor Gauss rule on a cell, in coordinates
  // relative to the centre (overridden where sigma separates).
  virtual double tensor_sum(const double* dx, const double* dy, const double* w, int n) const {
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      const double dy2 = dy[j] * dy[j];
      double row = 0;
      for (int i = 0; i < n; ++i) row += w[i] * sigma(dx[i] * dx[i] + dy2);
      sum += w[j] * row;
    }
    return sum;
  }

  // Geometry for the cubature.
  double support = kInf;  // sigma = 0 for r >= support
  double hole = 0;        // sigma = 0 for r <= hole
  bool smooth = true;     // sigma infinitely differentiable in the plane
  double scale = kInf;    // width over which an entire sigma varies (a Gaussian's s), else inf
  // Values of r^2 where sigma, S or T are not analytic: rims (> 0, kinks or edges), a cusp at the
  // centre (0), complex poles (< 0, e.g. Kuzmin's -a^2). rims holds the square roots of the
  // positive ones.
  std::vector<double> singular_r2, rims;

 protected:
  void set_singular(std::vector<double> r2) {
    singular_r2 = std::move(r2);
    for (double v : singular_r2)
      if (v > 0) rims.push_back(std::sqrt(v));
  }
};

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Maclaurin (Kalnajs) disk sigma = sigma0 sqrt(1 - R^2/a^2) and its smoother sibling
// sigma = sigma0 (1 - R^2/a^2)^(3/2): sigma0 (1 - x)^(k/2), x = R^2/a^2, k = 1 or 3.
class MaclaurinFamily : public Profile {
 public:
  MaclaurinFamily(double sigma0, double a, int k) : s0_(sigma0), a_(a), a2_(a * a), k_(k) {
    support = a;
    smooth = false;
    set_singular({a2_});
  }
  double sigma(double r2) const override {
    const double y = 1 - r2 / a2_;
    if (y <= 0) return 0;
    return k_ == 1 ? s0_ * std::sqrt(y) : s0_ * y * std::sqrt(y);
  }
  // S = sigma0 a^2/(k+2) (1 - b^(k+2)), b = sqrt(1-x); 1 - b^m = x/(1+b) sum_{i<m} b^i (m = k+2).
  double inner(double r2) const override {
    const double x = r2 / a2_;
    if (x >= 1) return total();
    const double b = std::sqrt(1 - x);
    double poly = 0, bi = 1;
    for (int i = 0; i < k_ + 2; ++i, bi *= b) poly += bi;
    return s0_ * a2_ / (k_ + 2) * x * poly / (1 + b);
  }
  // T = sigma0 a^2/(k+2) (1 - x)^((k+2)/2).
  double outer(double r2) const override {
    const double y = 1 - r2 / a2_;
    if (y <= 0) return 0;
    const double p = k_ == 1 ? y * std::sqrt(y) : y * y * std::sqrt(y);
    return s0_ * a2_ / (k_ + 2) * p;
  }
  double total() const override { return s0_ * a2_ / (k_ + 2); }
  double phi(double r) const override { return k_ == 1 ? phi1(r) : phi3(r); }
  double dphi_dr(double r) const override { return k_ == 1 ? dphi1(r) : dphi3(r); }
  std::string describe() const override {
    return std::string(k_ == 1 ? "maclaurin" : "maclaurin32") + " a=" + num(a_) + " sigma0=" + num(s0_) +
           (k_ == 1 ? " (sqrt edge at R=a)" : " ((1-R^2/a^2)^(3/2) edge at R=a)");
  }

 private:
  // k = 1. Inside: Phi = -(pi^2 sigma0 / (4a)) (2a^2 - R^2). Outside, with t = a/R:
  // Phi = -(sigma0 pi / (2a)) [(2a^2 - R^2) asin t + a sqrt(R^2 - a^2)] = -(sigma0 pi a / 2) f(t)/t^2,
  // f(t) = (2t^2 - 1) asin t + t sqrt(1 - t^2) = 4 int_0^t u asin u du
  //      = 4 sum d_n t^(2n+3) / ((2n+1)(2n+3))  (f ~ 4t^3/3: Phi -> -M/R).
  double phi1(double r) const {
    if (r <= a_) return -(kPi * kPi * s0_ * a_ / 4) * (2 - r * r / a2_);
    const double t = a_ / r;
    const double f = t < 0.5 ? 4 * dn_series(t, 3, [](int n) { return 1.0 / ((2 * n + 1) * (2 * n + 3)); })
                             : (2 * t * t - 1) * std::asin(t) + t * std::sqrt((1 - t) * (1 + t));
    return -(s0_ * kPi * a_ / 2) * f / (t * t);
  }
  // dPhi/dR = pi^2 sigma0 R / (2a) inside; (sigma0 pi / t) h(t) outside,
  // h(t) = asin t - t sqrt(1 - t^2) = 2 sum d_n t^(2n+3) / (2n+3).
  double dphi1(double r) const {
    if (r <= a_) return kPi * kPi * s0_ * r / (2 * a_);
    const double t = a_ / r;
    const double h = t < 0.5 ? 2 * dn_series(t, 3, [](int n) { return 1.0 / (2 * n + 3); })
                             : std::asin(t) - t * std::sqrt((1 - t) * (1 + t));
    return s0_ * kPi * h / t;
  }
  // k = 3: a superposition of k = 1 disks of radius s with weight 3 s ds / a^3. Inside:
  // Phi = -(3 pi^2 sigma0 a / 8) (1 - x + 3 x^2 / 8). Outside: Phi = -(3 pi sigma0 a / 2) F(t)/t^4,
  // F(t) = int_0^t u f(u) du = asin t (t^4/2 - t^2/2 + 3/16) + t sqrt(1-t^2) (3t^2/8 - 3/16)
  //      = 4 sum d_n t^(2n+5) / ((2n+1)(2n+3)(2n+5))   (F ~ 4t^5/15: Phi -> -M/R).
  double phi3(double r) const {
    const double x = r * r / a2_;
    if (r <= a_) return -(3 * kPi * kPi * s0_ * a_ / 8) * (1 - x + 0.375 * x * x);
    const double t = a_ / r, t2 = t * t;
    const double F =
        t < 0.5 ? 4 * dn_series(t, 5, [](int n) { return 1.0 / ((2 * n + 1) * (2 * n + 3) * (2 * n + 5)); })
                : std::asin(t) * (0.5 * t2 * t2 - 0.5 * t2 + 0.1875) +
                      t * std::sqrt((1 - t) * (1 + t)) * (0.375 * t2 - 0.1875);
    return -(3 * kPi * s0_ * a_ / 2) * F / (t2 * t2);
  }
  // dPhi/dR = (3 pi^2 sigma0 / 8) (2 R/a - 1.5 R^3/a^3) inside; (3 pi sigma0 / 2) G(t)/t^3 outside,
  // G(t) = t^2 f - 4F = asin t (t^2 - 3/4) + t sqrt(1-t^2) (3/4 - t^2/2) = 4 sum d_n t^(2n+5)/((2n+3)(2n+5)).
  double dphi3(double r) const {
    const double u = r / a_;
    if (r <= a_) return (3 * kPi * kPi * s0_ / 8) * (2 * u - 1.5 * u * u * u);
    const double t = a_ / r, t2 = t * t;
    const double G = t < 0.5 ? 4 * dn_series(t, 5, [](int n) { return 1.0 / ((2 * n + 3) * (2 * n + 5)); })
                             : std::asin(t) * (t2 - 0.75) + t * std::sqrt((1 - t) * (1 + t)) * (0.75 - 0.5 * t2);
    return (3 * kPi * s0_ / 2) * G / (t2 * t);
  }

  double s0_, a_, a2_;
  int k_;
};

// Uniform disk sigma = sigma0 for R < a. Inside, k = R/a: Phi = -4 sigma0 a E(k),
// dPhi/dR = 4 sigma0 (K(k) - E(k)) / k. Outside, k = a/R: Phi = -4 sigma0 R [E(k) - (1 - k^2) K(k)],
// dPhi/dR = 4 sigma0 (K(k) - E(k)). g is log-singular at the rim (Phi is finite there: -4 sigma0 a).
class Uniform final : public Profile {
 public:
  Uniform(double sigma0, double a) : s0_(sigma0), a_(a), a2_(a * a) {
    support = a;
    smooth = false;
    set_singular({a2_});
  }
  double sigma(double r2) const override { return r2 < a2_ ? s0_ : 0; }
  double inner(double r2) const override { return 0.5 * s0_ * std::min(r2, a2_); }
  double outer(double r2) const override { return r2 < a2_ ? 0.5 * s0_ * (a2_ - r2) : 0; }
  double total() const override { return 0.5 * s0_ * a2_; }
  double phi(double r) const override {
    if (r == a_) return -4 * s0_ * a_;  // E(1) = 1
    if (r < a_) {
      const Elliptic e = elliptic_k_kme(r / a_);
      return -4 * s0_ * a_ * (e.K - e.K_minus_E);
    }
    const double k = a_ / r;
    const Elliptic e = elliptic_k_kme(k);
    return -4 * s0_ * r * (k * k * e.K - e.K_minus_E);  // E - (1-k^2) K = k^2 K - (K - E)
  }
  double dphi_dr(double r) const override {
    if (r == a_) return kInf;
    if (r < a_) {
      if (r == 0) return 0;
      const double k = r / a_;
      return 4 * s0_ * elliptic_k_kme(k).K_minus_E / k;
    }
    return 4 * s0_ * elliptic_k_kme(a_ / r).K_minus_E;
  }
  std::string describe() const override { return "uniform a=" + num(a_) + " sigma0=" + num(s0_) + " (step at R=a)"; }

 private:
  double s0_, a_, a2_;
};

// Gaussian sigma = sigma0 exp(-R^2/(2 s^2)): Phi = -pi^(3/2) sqrt(2) s sigma0 e^-y I0(y),
// y = R^2/(4 s^2); dPhi/dR = pi^(3/2) sigma0 R / (sqrt(2) s) e^-y (I0(y) - I1(y)).
class Gaussian final : public Profile {
 public:
  Gaussian(double sigma0, double s)
      : s0_(sigma0), s_(s), phi0_(std::pow(kPi, 1.5) * std::sqrt(2.0) * s * sigma0),
        g0_(std::pow(kPi, 1.5) * sigma0 / (std::sqrt(2.0) * s)) {
    scale = s;
  }
  double sigma(double r2) const override { return s0_ * std::exp(-r2 / (2 * s_ * s_)); }
  double inner(double r2) const override { return -s0_ * s_ * s_ * std::expm1(-r2 / (2 * s_ * s_)); }
  double outer(double r2) const override { return s0_ * s_ * s_ * std::exp(-r2 / (2 * s_ * s_)); }
  double total() const override { return s0_ * s_ * s_; }
  // exp(-(x^2 + y^2)/(2 s^2)) = exp(-x^2/(2 s^2)) exp(-y^2/(2 s^2)): 2n exponentials, not n^2.
  double tensor_sum(const double* dx, const double* dy, const double* w, int n) const override {
    double sx = 0, sy = 0;
    for (int i = 0; i < n; ++i) {
      sx += w[i] * std::exp(-dx[i] * dx[i] / (2 * s_ * s_));
      sy += w[i] * std::exp(-dy[i] * dy[i] / (2 * s_ * s_));
    }
    return s0_ * sx * sy;
  }
  double phi(double r) const override { return -phi0_ * scaled_bessel_i(r * r / (4 * s_ * s_)).i0; }
  double dphi_dr(double r) const override { return g0_ * r * scaled_bessel_i(r * r / (4 * s_ * s_)).i0_minus_i1; }
  std::string describe() const override { return "gaussian s=" + num(s_) + " sigma0=" + num(s0_) + " (smooth)"; }

 private:
  double s0_, s_, phi0_, g0_;
};

// Exponential (Freeman) disk sigma = sigma0 exp(-R/Rd), y = R/(2 Rd):
// Phi = -pi sigma0 R [I0 K1 - I1 K0](y) = -2 pi sigma0 Rd A(y), dPhi/dR = 2 pi sigma0 y [I0 K0 - I1 K1]
// = 2 pi sigma0 B(y). For y > 20 the in-plane multipole series
// Phi = -(2 pi sigma0 Rd^2 / R) sum_n P_2n(0)^2 (2n+1)! (Rd/R)^(2n) (moments int sigma R^(2n+1) dR)
// is used instead: the Bessel products cancel to ~1/y^2 there, while the series' error is the
// mass beyond R, ~e^-2y. Cusp at the centre.
class Exponential final : public Profile {
 public:
  Exponential(double sigma0, double rd) : s0_(sigma0), rd_(rd) {
    scale = rd;
    smooth = false;
    set_singular({0.0});
  }
  double sigma(double r2) const override { return s0_ * std::exp(-std::sqrt(r2) / rd_); }
  // S = sigma0 Rd^2 (1 - (1 + u) e^-u), u = R/Rd; series sum_{k>=2} (-1)^k (k-1) u^k / k! for u < 1.
  double inner(double r2) const override {
    const double u = std::sqrt(r2) / rd_;
    if (u >= 1) return s0_ * rd_ * rd_ * (1 - (1 + u) * std::exp(-u));
    double term = u * u / 2, sum = 0;
    for (int k = 2; k < 40 && std::abs(term) > 1e-18 * std::abs(sum); ++k) {
      sum += term * (k - 1);
      term *= -u / (k + 1);
    }
    return s0_ * rd_ * rd_ * sum;
  }
  double outer(double r2) const override {
    const double u = std::sqrt(r2) / rd_;
    return s0_ * rd_ * rd_ * (1 + u) * std::exp(-u);
  }
  double total() const override { return s0_ * rd_ * rd_; }
  double phi(double r) const override {
    const double y = r / (2 * rd_);
    if (y > 20) return -(2 * kPi * s0_ * rd_ * rd_ / r) * multipole(rd_ / r, false);
    return -2 * kPi * s0_ * rd_ * exponential_disk_bessel(y).A;
  }
  double dphi_dr(double r) const override {
    const double y = r / (2 * rd_);
    if (y > 20) return (2 * kPi * s0_ * rd_ * rd_ / (r * r)) * multipole(rd_ / r, true);
    return 2 * kPi * s0_ * exponential_disk_bessel(y).B;
  }
  std::string describe() const override {
    return "exponential Rd=" + num(rd_) + " sigma0=" + num(s0_) + " (cusp at R=0)";
  }

 private:
  // sum_n P_2n(0)^2 (2n+1)! x^(2n) (times (2n+1) for the derivative); asymptotic, summed until the
  // terms stop decreasing or drop below rounding.
  static double multipole(double x, bool derivative) {
    double term = 1, sum = 1;  // n = 0
    for (int n = 1; n < 60; ++n) {
      const double next = term * (2.0 * n - 1) * (2.0 * n - 1) * (2.0 * n + 1) / (2.0 * n) * x * x;
      if (next > term) break;
      term = next;
      sum += derivative ? term * (2 * n + 1) : term;
      if (term < 1e-18 * sum) break;
    }
    return sum;
  }
  double s0_, rd_;
};

// Kuzmin disk sigma = a M / (2 pi (R^2 + a^2)^(3/2)): the field of a point mass M at z = -a seen
// from z > 0, so Phi(R, z) = -M / sqrt(R^2 + (a + |z|)^2) exactly. Smooth; poles at R^2 = -a^2.
class Kuzmin final : public Profile {
 public:
  Kuzmin(double mass, double a) : m_(mass), a_(a) { set_singular({-a * a}); }
  double sigma(double r2) const override {
    const double q2 = r2 + a_ * a_;
    return a_ * m_ / (2 * kPi * q2 * std::sqrt(q2));
  }
  // S = (M / 2 pi) (1 - a/q) = (M / 2 pi) R^2 / (q (q + a)), T = (M / 2 pi) a / q, q = sqrt(R^2 + a^2).
  double inner(double r2) const override {
    const double q = std::sqrt(r2 + a_ * a_);
    return m_ / (2 * kPi) * r2 / (q * (q + a_));
  }
  double outer(double r2) const override { return m_ / (2 * kPi) * a_ / std::sqrt(r2 + a_ * a_); }
  double total() const override { return m_ / (2 * kPi); }
  double phi(double r) const override { return -m_ / std::sqrt(r * r + a_ * a_); }
  double dphi_dr(double r) const override {
    const double q2 = r * r + a_ * a_;
    return m_ * r / (q2 * std::sqrt(q2));
  }
  bool has_phi3d() const override { return true; }
  double phi3d(double r, double z) const override {
    const double h = a_ + std::abs(z);
    return -m_ / std::sqrt(r * r + h * h);
  }
  std::string describe() const override { return "kuzmin a=" + num(a_) + " M=" + num(m_) + " (smooth)"; }

 private:
  double m_, a_;
};

// Ring bump delta sigma = A cos^2(pi (R - Rc) / w) for |R - Rc| < w/2 (the paper disk's rings):
// C^1, with second-derivative jumps at R = Rc -+ w/2. Density only. With d = R - R0 (R0 = Rc - w/2),
// sigma = A sin^2(pi d / w), and the enclosed mass is S = A (R0 J0(d) + J1(d)), the outer mass
// T = A (R1 J0(d') - J1(d')), d' = R1 - R, where
// J0(d) = int_0^d sin^2(pi t/w) dt = (k d - sin k d) / (2k), k = 2 pi / w,
// J1(d) = int_0^d t sin^2(pi t/w) dt = d (k d - sin k d) / (2k) - (x - sin x)(x + sin x) / k^2, x = k d/2
// (forms without cancellation near the edges).
class RingBump final : public Profile {
 public:
  RingBump(double amp, double rc, double width)
      : amp_(amp), rc_(rc), w_(width), r0_(rc - width / 2), r1_(rc + width / 2), k_(2 * kPi / width) {
    support = r1_;
    hole = r0_;
    smooth = false;
    set_singular({r0_ * r0_, r1_ * r1_, 0.0});  // 0: S and T are functions of R, not R^2
  }
  double sigma(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_ || r >= r1_) return 0;
    const double c = std::cos(kPi * (r - rc_) / w_);
    return amp_ * c * c;
  }
  double inner(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_) return 0;
    if (r >= r1_) return total();
    const double d = r - r0_;
    return amp_ * (r0_ * j0(d) + j1(d));
  }
  double outer(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_) return total();
    if (r >= r1_) return 0;
    const double d = r1_ - r;
    return amp_ * (r1_ * j0(d) - j1(d));
  }
  double total() const override { return amp_ * w_ * rc_ / 2; }
  bool has_potential() const override { return false; }
  double phi(double) const override { throw std::logic_error("ring bump has no potential"); }
  double dphi_dr(double) const override { throw std::logic_error("ring bump has no potential"); }
  std::string describe() const override {
    return "ring bump " + num(amp_) + " cos^2 at r=" + num(rc_) + " width " + num(w_);
  }

 private:
  double j0(double d) const { return x_minus_sin(k_ * d) / (2 * k_); }
  double j1(double d) const {
    const double x = 0.5 * k_ * d;
    return d * x_minus_sin(k_ * d) / (2 * k_) - x_minus_sin(x) * (x + std::sin(x)) / (k_ * k_);
  }
  double amp_, rc_, w_, r0_, r1_, k_;
};

// ------------------------------------------------------------------------------------------------
// One-dimensional graded Gauss–Legendre integration with known singularities.

// A point of the complex plane of the integration variable where the integrand is not analytic.
struct Singularity {
  double re, im;
};
struct Singularities {
  std::array<Singularity, 32> s{};
  int n = 0;
  void add(double re, double im) {
    if (n < int(s.size())) s[n++] = {re, im};
  }
};

// 16-point Gauss–Legendre on [a, b]. flag 1 (2): the left (right) end is an algebraic branch point
// (a rim crossing, where the integrand goes like d^(m/2) with d the distance to the end): the
// substitution t = end -+ len u^2 makes it analytic in u.
template <class F>
double gauss_piece(const F& f, double a, double b, int flag) {
  const GaussRule& g = gauss_rule(16);
  const double len = b - a;
  double sum = 0;
  if (flag == 0) {
    const double m = 0.5 * (a + b), h = 0.5 * len;
    for (int i = 0; i < 16; ++i) sum += g.w[i] * f(m + h * g.x[i]);
    return sum * h;
  }
  for (int i = 0; i < 16; ++i) {
    const double u = 0.5 * (1 + g.x[i]);
    sum += g.w[i] * u * f(flag == 1 ? a + len * u * u : b - len * u * u);
  }
  return sum * len;  // dt = 2 len u du, du = dx / 2
}

// Bisects [a, b] until every singularity (other than the flagged end's own) is at least one piece
// length away and the piece is shorter than max_len; 16 Gauss points are then exact to ~1e-20 (a
// Bernstein ellipse of parameter >= 4.6 fits; for a Gaussian of width s, a piece of 1.5 s).
// Near a singularity the pieces shrink geometrically, so a singularity at distance e costs
// log2(len/e) extra pieces.
template <class F>
double graded_integral(const F& f, double a, double b, int flag, const Singularities& sing, double max_len,
                       int depth = 0) {
  const double len = b - a;
  bool resolved = len <= max_len;
  for (int i = 0; resolved && i < sing.n; ++i) {
    const Singularity& s = sing.s[i];
    if (s.im == 0 && ((flag == 1 && s.re == a) || (flag == 2 && s.re == b))) continue;
    const double dx = s.re < a ? a - s.re : (s.re > b ? s.re - b : 0.0);
    if (dx * dx + s.im * s.im < len * len) resolved = false;
  }
  if (resolved || depth >= 60) return gauss_piece(f, a, b, flag);
  const double m = 0.5 * (a + b);
  return graded_integral(f, a, m, flag == 1 ? 1 : 0, sing, max_len, depth + 1) +
         graded_integral(f, m, b, flag == 2 ? 2 : 0, sing, max_len, depth + 1);
}

// Integral over [ta, tb] of f(t) whose singularities are the real points `real` (branch points:
// breakpoints with the substitution where inside, or at an end within rounding) and the complex
// `cplx`. skip(l, r) says a piece is identically zero.
struct Breakpoint {
  double t;
  bool flag;
};
template <class F, class Skip>
double integral_with_breaks(const F& f, double ta, double tb, const Singularities& real, Singularities sing,
                            double max_len, Skip skip) {
  const double tiny = 1e-14 * (tb - ta);
  std::array<Breakpoint, 40> bp{};
  int nb = 0;
  bp[nb++] = {ta, false};
  Breakpoint last{tb, false};
  for (int i = 0; i < real.n; ++i) {
    const double t = real.s[i].re;
    if (std::abs(t - ta) <= tiny) {
      bp[0].flag = true;
      sing.add(ta, 0);
    } else if (std::abs(t - tb) <= tiny) {
      last.flag = true;
      sing.add(tb, 0);
    } else {
      sing.add(t, 0);
      if (t > ta && t < tb && nb < int(bp.size()) - 1) bp[nb++] = {t, true};
    }
  }
  std::sort(bp.begin() + 1, bp.begin() + nb, [](const Breakpoint& x, const Breakpoint& y) { return x.t < y.t; });
  bp[nb++] = last;
  double sum = 0;
  for (int i = 0; i + 1 < nb; ++i) {
    const double l = bp[i].t, r = bp[i + 1].t;
    if (!(r > l)) {  // coincident breakpoints (a tangent circle): keep the flag on the survivor
      bp[i + 1].flag = bp[i + 1].flag || bp[i].flag;
      continue;
    }
    if (skip(l, r)) continue;
    const bool fl = bp[i].flag, fr = bp[i + 1].flag;
    if (fl && fr) {
      const double m = 0.5 * (l + r);
      sum += graded_integral(f, l, m, 1, sing, max_len) + graded_integral(f, m, r, 2, sing, max_len);
    } else {
      sum += graded_integral(f, l, r, fl ? 1 : (fr ? 2 : 0), sing, max_len);
    }
  }
  return sum;
}

// ------------------------------------------------------------------------------------------------
// Integrals of one profile over a rectangle, by Green's theorem (see the file header).

// int_{ta}^{tb} F(p^2 + t^2) / (p^2 + t^2) dt along an edge whose line passes at distance |p| from
// the centre, t measured from the foot of the perpendicular; F = S (inner form) or -T (outer
// form). The edge meets rim r where t = -+sqrt(r^2 - p^2); a singular r^2 <= 0 sits off the line at
// t = +-i sqrt(p^2 - r^2), nearest the foot t = 0, which is therefore a breakpoint too.
double edge_integral(const Profile& P, bool inner, double p2, double ta, double tb) {
  Singularities branch, cplx;
  auto add = [&](double r2) {
    const double D = r2 - p2;
    if (D > 0) {
      const double t = std::sqrt(D);
      branch.add(t, 0);
      branch.add(-t, 0);
    } else if (D == 0) {
      branch.add(0, 0);  // tangent: a double crossing at the foot
    } else {
      cplx.add(0, std::sqrt(-D));
    }
  };
  for (double r2 : P.singular_r2) add(r2);
  if (!inner) add(0.0);  // T / rho^2 has a pole at the centre
  const double sup2 = P.support * P.support, hole2 = P.hole * P.hole;
  auto f = [&](double t) {
    const double r2 = p2 + t * t;
    return (inner ? P.inner(r2) : -P.outer(r2)) / r2;
  };
  // Pieces lie on one side of the foot, so rho is monotone on each: zero pieces are detected from
  // the nearer end (outer form beyond the support, inner form inside the hole).
  auto skip = [&](double l, double r) {
    const double near2 = p2 + (l >= 0 ? l * l : (r <= 0 ? r * r : 0.0));
    const double far2 = p2 + std::max(l * l, r * r);
    return (!inner && near2 >= sup2) || (inner && far2 <= hole2);
  };
  const double max_len = 1.5 * P.scale;
  if (!(ta < 0 && tb > 0)) return integral_with_breaks(f, ta, tb, branch, cplx, max_len, skip);
  // The foot inside the edge: integrate its two sides separately so it is an end of both.
  return integral_with_breaks(f, ta, 0.0, branch, cplx, max_len, skip) +
         integral_with_breaks(f, 0.0, tb, branch, cplx, max_len, skip);
}

// int int sigma dA over [X0, X1] x [Y0, Y1] (coordinates relative to the profile's centre), as the
// flux of F = S(rho) rho_vec / rho^2 out of the rectangle (edge normals counter-clockwise:
// bottom -Y0, right X1, top Y1, left -X0 times the edge integrals). Far from the centre, where S is
// close to the total, the outer form F = -T rho_vec / rho^2 (valid when the centre is outside the
// rectangle) keeps the integrands as small as the result.
double green_rect(const Profile& P, double X0, double X1, double Y0, double Y1) {
  const bool contains = X0 <= 0 && X1 >= 0 && Y0 <= 0 && Y1 >= 0;
  const double xm = 0.5 * (X0 + X1), ym = 0.5 * (Y0 + Y1), rm2 = xm * xm + ym * ym;
  const bool inner = contains || P.inner(rm2) <= P.outer(rm2);
  double sum = 0;
  if (Y0 != 0) sum -= Y0 * edge_integral(P, inner, Y0 * Y0, X0, X1);
  if (Y1 != 0) sum += Y1 * edge_integral(P, inner, Y1 * Y1, X0, X1);
  if (X1 != 0) sum += X1 * edge_integral(P, inner, X1 * X1, Y0, Y1);
  if (X0 != 0) sum -= X0 * edge_integral(P, inner, X0 * X0, Y0, Y1);
  return sum;
}

// Mass of the profile outside the rectangle (relative coordinates). With the centre strictly
// inside, it is the (positive) flux of T rho_vec / rho^2 out of the rectangle: no cancellation.
double mass_outside_rect(const Profile& P, double X0, double X1, double Y0, double Y1) {
  if (X0 < 0 && X1 > 0 && Y0 < 0 && Y1 > 0) {
    return -(-Y0 * edge_integral(P, false, Y0 * Y0, X0, X1) + Y1 * edge_integral(P, false, Y1 * Y1, X0, X1) +
             X1 * edge_integral(P, false, X1 * X1, Y0, Y1) - X0 * edge_integral(P, false, X0 * X0, Y0, Y1));
  }
  return 2 * kPi * P.total() - green_rect(P, X0, X1, Y0, Y1);
}

// Minimal and maximal distance from the centre to the rectangle.
struct RadialRange {
  double rmin2, rmax2;
};
RadialRange radial_range(double X0, double X1, double Y0, double Y1) {
  const double dx = X0 > 0 ? X0 : (X1 < 0 ? -X1 : 0.0), dy = Y0 > 0 ? Y0 : (Y1 < 0 ? -Y1 : 0.0);
  const double fx = std::max(std::abs(X0), std::abs(X1)), fy = std::max(std::abs(Y0), std::abs(Y1));
  return {dx * dx + dy * dy, fx * fx + fy * fy};
}

// Distance from the radial range [rmin, rmax] to the nearest singularity of the profile: a rim's
// distance, sqrt(rmin^2 - r2) for a singular r2 <= 0 (a pole at R^2 = r2 lies that far from the
// real plane), or the scale of an entire sigma.
double singular_distance(const Profile& P, double rmin2, double rmax2) {
  double d = P.scale;
  const double rmin = std::sqrt(rmin2), rmax = std::sqrt(rmax2);
  for (double r : P.rims) d = std::min(d, r < rmin ? rmin - r : (r > rmax ? r - rmax : 0.0));
  for (double r2 : P.singular_r2)
    if (r2 <= 0) d = std::min(d, std::sqrt(rmin2 - r2));
  return d;
}

// Tensor Gauss–Legendre order for a cell of width w whose nearest singularity is d away: the
// n-point error falls like rho^(-2n) with rho = z + sqrt(z^2 - 1), z = 1 + 2 d / w, and the
// thresholds below keep it under ~1e-15 of sigma (checked in the tests at cells down to 1/2048 of
// the extent). 0: no fixed rule suffices; integrate exactly along the edges instead.
int gauss_order(double d, double w) {
  const double q = d / w;
  if (q >= 18) return 4;
  if (q >= 4) return 6;
  if (q >= 2.5) return 8;
  return 0;
}

// ------------------------------------------------------------------------------------------------
// A disk as a sum of radial profiles, each with its own centre.

struct Component {
  std::unique_ptr<Profile> profile;
  double cx = 0, cy = 0;
};

class ComposedDisk final : public AnalyticDisk {
 public:
  ComposedDisk(std::string name, double extent, std::vector<Component> parts, std::string description = {})
      : name_(std::move(name)), extent_(extent), parts_(std::move(parts)), description_(std::move(description)) {
    if (parts_.empty() || parts_.size() > 16) throw std::logic_error("a disk needs 1 to 16 components");
    if (description_.empty()) description_ = parts_.front().profile->describe();
  }

  std::string name() const override { return name_; }
  bool has_potential() const override {
    return std::all_of(parts_.begin(), parts_.end(), [](const Component& c) { return c.profile->has_potential(); });
  }
  double sigma(double x, double y) const override {
    double s = 0;
    for (const Component& c : parts_) {
      const double dx = x - c.cx, dy = y - c.cy;
      s += c.profile->sigma(dx * dx + dy * dy);
    }
    return s;
  }
  double phi(double x, double y) const override {
    require_potential("phi");
    double p = 0;
    for (const Component& c : parts_) {
      const double dx = x - c.cx, dy = y - c.cy;
      p += c.profile->phi(std::sqrt(dx * dx + dy * dy));
    }
    return p;
  }
  // g = -sum dPhi_c/dR (x - x_c)/R per component (zero at a component's own centre).
  Vec2 accel(double x, double y) const override {
    require_potential("accel");
    Vec2 g;
    for (const Component& c : parts_) {
      const double dx = x - c.cx, dy = y - c.cy, r = std::sqrt(dx * dx + dy * dy);
      if (r == 0) continue;
      const double f = -c.profile->dphi_dr(r) / r;  // infinite on the uniform disk's rim
      if (dx != 0) g.x += f * dx;
      if (dy != 0) g.y += f * dy;
    }
    return g;
  }
  double phi3d(double x, double y, double z) const override {
    for (const Component& c : parts_)
      if (!c.profile->has_phi3d()) return AnalyticDisk::phi3d(x, y, z);
    double p = 0;
    for (const Component& c : parts_) p += c.profile->phi3d(std::hypot(x - c.cx, y - c.cy), z);
    return p;
  }
  double mass() const override {
    double m = 0;
    for (const Component& c : parts_) m += 2 * kPi * c.profile->total();
    return m;
  }
  double support_radius() const override {
    double r = 0;
    for (const Component& c : parts_) r = std::max(r, std::hypot(c.cx, c.cy) + c.profile->support);
    return r;
  }
  double extent() const override { return extent_; }
  double mass_outside_extent() const override {
    const double L = extent_;
    double out = 0;
    for (const Component& c : parts_) out += mass_outside_rect(*c.profile, -L - c.cx, L - c.cx, -L - c.cy, L - c.cy);
    return std::max(0.0, out) / mass();
  }
  bool smooth() const override {
    return std::all_of(parts_.begin(), parts_.end(), [](const Component& c) { return c.profile->smooth; });
  }
  std::string description() const override { return description_; }

  double cell_average(double xa, double xb, double ya, double yb) const override;
  double sector_average(double ra, double rb, double pa, double pb) const override;

 private:
  void require_potential(const char* what) const {
    if (!has_potential())
      throw std::logic_error(std::string(what) + " not available for " + name_ + " (density only)");
  }
  double offcentre_sector(const Component& c, double ra, double rb, double pa, double pb, int depth) const;

  std::string name_;
  double extent_;
  std::vector<Component> parts_;
  std::string description_;
};

// Mean of sigma over the cell: per component, nothing (outside its support), a tensor Gauss rule
// (far from its singularities; one shared rule for all such components), or the exact edge
// integral (cells on or near a rim or cusp, or too wide for the profile's scale).
double ComposedDisk::cell_average(double xa, double xb, double ya, double yb) const {
  if (!(xb > xa && yb > ya)) throw std::invalid_argument("cell_average needs xa < xb and ya < yb");
  const double hx = xb - xa, hy = yb - ya, w = std::max(hx, hy);
  double integral = 0;
  std::uint32_t gauss_parts = 0;
  int n = 0;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    const Component& c = parts_[k];
    const Profile& P = *c.profile;
    const double X0 = xa - c.cx, X1 = xb - c.cx, Y0 = ya - c.cy, Y1 = yb - c.cy;
    const RadialRange rr = radial_range(X0, X1, Y0, Y1);
    if (rr.rmin2 >= P.support * P.support || rr.rmax2 <= P.hole * P.hole) continue;
    const int order = gauss_order(singular_distance(P, rr.rmin2, rr.rmax2), w);
    if (order == 0) {
      integral += green_rect(P, X0, X1, Y0, Y1);
    } else {
      gauss_parts |= 1u << k;
      n = std::max(n, order);
    }
  }
  double gauss = 0;
  if (gauss_parts) {
    const GaussRule& g = gauss_rule(n);
    const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb);
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      if (!(gauss_parts & (1u << k))) continue;
      const Component& c = parts_[k];
      const Profile& P = *c.profile;
      double dx[16], dy[16];
      for (int i = 0; i < n; ++i) {
        dx[i] = xm + 0.5 * hx * g.x[i] - c.cx;
        dy[i] = ym + 0.5 * hy * g.x[i] - c.cy;
      }
      gauss += P.tensor_sum(dx, dy, g.w.data(), n);
    }
  }
  return integral / (hx * hy) + 0.25 * gauss;
}

// Area-weighted mean over ra < r < rb, pa < phi < pb. A component centred at the origin contributes
// (pb - pa) int sigma r dr, integrated exactly in r (breakpoints and substitutions at its rims); an
// off-centre one (a clump) a tensor Gauss rule in (r, phi), subdivided to the profile's scale.
double ComposedDisk::sector_average(double ra, double rb, double pa, double pb) const {
  if (!(ra >= 0 && rb > ra && pb > pa)) throw std::invalid_argument("sector_average needs 0 <= ra < rb, pa < pb");
  double integral = 0;
  for (const Component& c : parts_) {
    const Profile& P = *c.profile;
    if (c.cx != 0 || c.cy != 0) {
      integral += offcentre_sector(c, ra, rb, pa, pb, 0);
      continue;
    }
    if (ra >= P.support || rb <= P.hole) continue;
    Singularities real, cplx;
    for (double r : P.rims) real.add(r, 0);  // sigma r is analytic in r at r = 0 for all profiles
    for (double r : P.rims) cplx.add(-r, 0);
    for (double r2 : P.singular_r2)
      if (r2 < 0) cplx.add(0, std::sqrt(-r2));
    auto f = [&](double r) { return P.sigma(r * r) * r; };
    auto skip = [&](double l, double r) { return l >= P.support || r <= P.hole; };
    integral += (pb - pa) * integral_with_breaks(f, ra, rb, real, cplx, 1.5 * P.scale, skip);
  }
  return integral / (0.5 * (pb - pa) * (rb - ra) * (rb + ra));
}

// Off-centre component over a sector: tensor Gauss–Legendre in (r, phi) on sigma r, the order from
// the distance to the component's singularities relative to the sector's size (bounded by the
// distance from the sector's middle to its corners); quartered where no order suffices. Exact for
// smooth components (the clumps); for an off-centre rim it converges only algebraically (no named
// disk has one).
double ComposedDisk::offcentre_sector(const Component& c, double ra, double rb, double pa, double pb,
                                      int depth) const {
  const Profile& P = *c.profile;
  const double rm = 0.5 * (ra + rb), pm = 0.5 * (pa + pb);
  const double mx = rm * std::cos(pm), my = rm * std::sin(pm);
  double bound = 0;
  for (double r : {ra, rb})
    for (double p : {pa, pb}) bound = std::max(bound, std::hypot(r * std::cos(p) - mx, r * std::sin(p) - my));
  const double dc = std::hypot(mx - c.cx, my - c.cy);
  const double rmin = std::max(0.0, dc - bound), rmax = dc + bound;
  if (rmin >= P.support || rmax <= P.hole) return 0;
  const double w = std::max(rb - ra, rb * (pb - pa));
  int n = gauss_order(singular_distance(P, rmin * rmin, rmax * rmax), w);
  if (n == 0 && depth < 12) {
    return offcentre_sector(c, ra, rm, pa, pm, depth + 1) + offcentre_sector(c, rm, rb, pa, pm, depth + 1) +
           offcentre_sector(c, ra, rm, pm, pb, depth + 1) + offcentre_sector(c, rm, rb, pm, pb, depth + 1);
  }
  if (n == 0) n = 16;
  const GaussRule& g = gauss_rule(n);
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    const double p = pm + 0.5 * (pb - pa) * g.x[j], cp = std::cos(p), sp = std::sin(p);
    double row = 0;
    for (int i = 0; i < n; ++i) {
      const double r = rm + 0.5 * (rb - ra) * g.x[i], dx = r * cp - c.cx, dy = r * sp - c.cy;
      row += g.w[i] * P.sigma(dx * dx + dy * dy) * r;
    }
    sum += g.w[j] * row;
  }
  return 0.25 * (rb - ra) * (pb - pa) * sum;
}

// ------------------------------------------------------------------------------------------------
// Generic adaptive cubature for disks that describe no structure (the base-class default): a tensor
// 8-point Gauss rule compared against the sum over the four quarters, quartering where they differ.

template <class F>
double gauss8(const F& f, double xa, double xb, double ya, double yb) {
  const GaussRule& g = gauss_rule(8);
  const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb), hx = 0.5 * (xb - xa), hy = 0.5 * (yb - ya);
  double s = 0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) s += g.w[i] * g.w[j] * f(xm + hx * g.x[i], ym + hy * g.x[j]);
  return s * hx * hy;
}

template <class F>
double adaptive_cubature(const F& f, double xa, double xb, double ya, double yb, double whole, double tol,
                         int depth) {
  const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb);
  const double q[4] = {gauss8(f, xa, xm, ya, ym), gauss8(f, xm, xb, ya, ym), gauss8(f, xa, xm, ym, yb),
                       gauss8(f, xm, xb, ym, yb)};
  const double parts = q[0] + q[1] + q[2] + q[3];
  if (std::abs(parts - whole) <= tol || depth >= 10) return parts;
  return adaptive_cubature(f, xa, xm, ya, ym, q[0], tol / 2, depth + 1) +
         adaptive_cubature(f, xm, xb, ya, ym, q[1], tol / 2, depth + 1) +
         adaptive_cubature(f, xa, xm, ym, yb, q[2], tol / 2, depth + 1) +
         adaptive_cubature(f, xm, xb, ym, yb, q[3], tol / 2, depth + 1);
}

template <class F>
double adaptive_mean(const F& f, double xa, double xb, double ya, double yb) {
  const double whole = gauss8(f, xa, xb, ya, yb);
  return adaptive_cubature(f, xa, xb, ya, yb, whole, 1e-13 * std::abs(whole) + 1e-300, 0);
}

// ------------------------------------------------------------------------------------------------
// The named disks.

std::vector<Component> single(std::unique_ptr<Profile> p) {
  std::vector<Component> v;
  v.push_back({std::move(p), 0, 0});
  return v;
}

std::unique_ptr<AnalyticDisk> build(std::string_view name) {
  if (name == "maclaurin")
    return std::make_unique<ComposedDisk>("maclaurin", 1.25, single(std::make_unique<MaclaurinFamily>(1.0, 1.0, 1)));
  if (name == "maclaurin32")
    return std::make_unique<ComposedDisk>("maclaurin32", 1.25, single(std::make_unique<MaclaurinFamily>(1.0, 1.0, 3)));
  if (name == "uniform")
    return std::make_unique<ComposedDisk>("uniform", 1.25, single(std::make_unique<Uniform>(1.0, 1.0)));
  if (name == "gaussian")
    return std::make_unique<ComposedDisk>("gaussian", 1.2, single(std::make_unique<Gaussian>(1.0, 0.15)));
  if (name == "exponential")
    return std::make_unique<ComposedDisk>("exponential", 1.25, single(std::make_unique<Exponential>(1.0, 0.0625)));
  if (name == "kuzmin")
    return std::make_unique<ComposedDisk>("kuzmin", 1.25, single(std::make_unique<Kuzmin>(1.0, 0.0625)));
  if (name == "clumps") {
    std::vector<Component> v;
    v.push_back({std::make_unique<MaclaurinFamily>(1.0, 1.0, 3), 0, 0});
    struct Clump {
      double x, y, s, sigma0;
    };
    for (const Clump& k : {Clump{0.45, 0.20, 0.05, 3.0}, Clump{-0.30, 0.50, 0.08, 2.0}, Clump{0.10, -0.60, 0.04, 4.0}})
      v.push_back({std::make_unique<Gaussian>(k.sigma0, k.s), k.x, k.y});
    return std::make_unique<ComposedDisk>(
        "clumps", 1.25, std::move(v),
        "clumps: maclaurin32 a=1 sigma0=1 + gaussians (x,y,s,sigma0) = (0.45,0.2,0.05,3), (-0.3,0.5,0.08,2), "
        "(0.1,-0.6,0.04,4) (edge at R=1)");
  }
  if (name == "paper-disk") {
    // The paper's initial disk: Maclaurin M = 0.5, R = 2 (sigma0 = 3M / (2 pi R^2)) plus rings.
    constexpr double M = 0.5, R = 2, amp = 0.005, width = 0.1;
    std::vector<Component> v;
    v.push_back({std::make_unique<MaclaurinFamily>(3 * M / (2 * kPi * R * R), R, 1), 0, 0});
    for (double rk : {0.8, 1.2, 1.6}) v.push_back({std::make_unique<RingBump>(amp, rk, width), 0, 0});
    return std::make_unique<ComposedDisk>(
        "paper-disk", 2.5, std::move(v),
        "paper-disk: maclaurin M=0.5 R=2 + cos^2 rings 0.005 wide 0.1 at r=0.8,1.2,1.6 (density only)");
  }
  return nullptr;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// AnalyticDisk defaults.

double AnalyticDisk::phi3d(double, double, double) const {
  throw std::logic_error("phi3d not available for " + name());
}

double AnalyticDisk::cell_average(double xa, double xb, double ya, double yb) const {
  if (!(xb > xa && yb > ya)) throw std::invalid_argument("cell_average needs xa < xb and ya < yb");
  auto f = [this](double x, double y) { return sigma(x, y); };
  return adaptive_mean(f, xa, xb, ya, yb) / ((xb - xa) * (yb - ya));
}

double AnalyticDisk::sector_average(double ra, double rb, double pa, double pb) const {
  if (!(ra >= 0 && rb > ra && pb > pa)) throw std::invalid_argument("sector_average needs 0 <= ra < rb, pa < pb");
  auto f = [this](double r, double p) { return sigma(r * std::cos(p), r * std::sin(p)) * r; };
  return adaptive_mean(f, ra, rb, pa, pb) / (0.5 * (pb - pa) * (rb - ra) * (rb + ra));
}

namespace {

class RotatedDisk final : public AnalyticDisk {
 public:
  RotatedDisk(const AnalyticDisk& base, double rotation)
      : base_(base), rot_(rotation), c_(std::cos(rotation)), s_(std::sin(rotation)) {}

  std::string name() const override { return base_.name(); }
  bool has_potential() const override { return base_.has_potential(); }
  double sigma(double x, double y) const override { return base_.sigma(back_x(x, y), back_y(x, y)); }
  double phi(double x, double y) const override { return base_.phi(back_x(x, y), back_y(x, y)); }
  Vec2 accel(double x, double y) const override {
    const Vec2 b = base_.accel(back_x(x, y), back_y(x, y));
    return {c_ * b.x - s_ * b.y, s_ * b.x + c_ * b.y};
  }
  double phi3d(double x, double y, double z) const override { return base_.phi3d(back_x(x, y), back_y(x, y), z); }
  double mass() const override { return base_.mass(); }
  double support_radius() const override { return base_.support_radius(); }
  double extent() const override { return base_.extent(); }
  double mass_outside_extent() const override { return base_.mass_outside_extent(); }
  bool smooth() const override { return base_.smooth(); }
  std::string description() const override {
    std::ostringstream d;
    d << base_.description();
    if (rot_ != 0) d << ", turned by " << rot_ << " rad";
    return d.str();
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    return rot_ == 0 ? base_.cell_average(xa, xb, ya, yb) : AnalyticDisk::cell_average(xa, xb, ya, yb);
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    return base_.sector_average(ra, rb, pa - rot_, pb - rot_);
  }

 private:
  double back_x(double x, double y) const { return c_ * x + s_ * y; }
  double back_y(double x, double y) const { return -s_ * x + c_ * y; }

  const AnalyticDisk& base_;
  double rot_, c_, s_;
};

}  // namespace

std::unique_ptr<AnalyticDisk> rotated_disk(const AnalyticDisk& base, double rotation) {
  if (!std::isfinite(rotation)) throw InputError("rotation must be finite");
  return std::make_unique<RotatedDisk>(base, rotation);
}

std::vector<std::string> disk_names() {
  return {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "kuzmin", "clumps", "paper-disk"};
}

std::unique_ptr<AnalyticDisk> make_disk(std::string_view name) {
  if (auto d = build(name)) return d;
  std::string known;
  for (const std::string& n : disk_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown disk '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace diskgrav
