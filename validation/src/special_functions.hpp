// Special functions of the analytic disks' potentials: x - sin x, the d_n series of the Maclaurin
// exteriors, complete elliptic integrals (uniform disk), scaled modified Bessel functions (Gaussian
// disk) and the exponential disk's Bessel products.
#pragma once
#include <cmath>

namespace diskgrav::analytic {

// x - sin x without cancellation (the ring bump's enclosed mass near its edges).
double x_minus_sin(double x);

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


// Complete elliptic integrals K(k) and K(k) - E(k), modulus 0 <= k < 1 (arithmetic-geometric mean).
struct Elliptic {
  double K, K_minus_E;
};
Elliptic elliptic_k_kme(double k);

// e^-y I0(y), e^-y I1(y) and e^-y (I0(y) - I1(y)) for y >= 0; never overflows.
struct ScaledI {
  double i0, i1, i0_minus_i1;
};
ScaledI scaled_bessel_i(double y);

// The exponential disk's A(y) = y [I0 K1 - I1 K0] and B(y) = y [I0 K0 - I1 K1], 0 <= y <= 20.
struct BesselAB {
  double A, B;
};
BesselAB exponential_disk_bessel(double y);

}  // namespace diskgrav::analytic
