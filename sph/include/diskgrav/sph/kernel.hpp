// The 2D Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012, table 1) in terms of its support
// radius H: W(r, H) = 7 / (pi H^2) (1 - q)^4 (1 + 4 q), q = r / H < 1. Chosen over the M4 spline
// because Wendland kernels are free of the pairing instability at the ~30 neighbours used here.
#pragma once
#include <numbers>

namespace diskgrav::sph {

struct WendlandC2 {
  static constexpr double norm = 7.0 / std::numbers::pi;

  // W(r, H).
  static double w(double r, double H) {
    const double q = r / H;
    if (q >= 1) return 0;
    const double a = 1 - q, a2 = a * a;
    return norm / (H * H) * a2 * a2 * (1 + 4 * q);
  }
  // dW/dr (<= 0).
  static double dw_dr(double r, double H) {
    const double q = r / H;
    if (q >= 1) return 0;
    const double a = 1 - q;
    return norm / (H * H * H) * (-20 * q * a * a * a);
  }
  // dW/dH at fixed r: -(2 f(q) + q f'(q)) / H^3 for W = f(q) / H^2 in two dimensions.
  static double dw_dh(double r, double H) {
    const double q = r / H;
    if (q >= 1) return 0;
    const double a = 1 - q, a3 = a * a * a;
    const double f = a3 * a * (1 + 4 * q), fp = -20 * q * a3;
    return -norm / (H * H * H) * (2 * f + q * fp);
  }
};

}  // namespace diskgrav::sph
