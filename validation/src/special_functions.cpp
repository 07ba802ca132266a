// The special functions of the analytic disks, each to rounding error over its documented range.
#include "special_functions.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace diskgrav::analytic {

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

// Complete elliptic integrals K(k) and K(k) - E(k) (modulus k, 0 <= k < 1) by the arithmetic-
// geometric mean: K = pi / (2 a_N), K - E = K sum_n 2^(n-1) c_n^2 with c_0 = k and
// c_{n+1} = c_n^2 / (4 a_{n+1}). Every term is positive, so K - E keeps full relative precision
// for small k (where E is within k^2 of K). Five or six iterations.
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
  const double K = std::numbers::pi / (2 * a);
  return {K, K * sum};
}

// Exponentially scaled modified Bessel functions of the first kind: e^-y I0(y), e^-y I1(y) and
// e^-y (I0(y) - I1(y)), for y >= 0. Power series (positive terms) up to y = 20, the Hankel
// asymptotic series beyond (truncation error ~ e^-2y < 1e-17); the difference is summed term by
// term so it keeps its precision where I0 and I1 agree to many digits. Never overflows.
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
  const double pre = 1 / std::sqrt(2 * std::numbers::pi * y);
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

}  // namespace diskgrav::analytic
