// Adaptive Gauss-Kronrod (7/15 points) quadrature on an interval: the polar solver's cell integrals and
// the tests' independent references of them (docs/polar-solver.md "The cell-integrated kernel").
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

namespace diskgrav {

namespace gauss_kronrod {
// Kronrod nodes on [-1, 1] (odd ones are the 7-point Gauss nodes), from the outermost to the centre.
inline constexpr std::array<double, 8> node = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851, 0.864864423359769072789712788640926,
    0.741531185599394439863864773280788, 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
inline constexpr std::array<double, 8> kronrod_weight = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204, 0.104790010322250183839876322541518,
    0.140653259715525918745189590510238, 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr std::array<double, 4> gauss_weight = {0.129484966168869693270611432679082,
                                                        0.279705391489276667901467771423780,
                                                        0.381830050505118944950369775488975,
                                                        0.417959183673469387755102040816327};

struct Estimate {
  double kronrod = 0, error = 0;  // the 15-point value and |K15 - G7|, a pessimistic bound of its error
  double magnitude = 0;           // the 15-point value of int |f|: the scale of its round-off
};

template <class F>
Estimate rule(const F& f, double a, double b) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = kronrod_weight[7] * fc, g = gauss_weight[3] * fc, m = kronrod_weight[7] * std::abs(fc);
  for (int n = 0; n < 7; ++n) {
    const double fl = f(c - h * node[n]), fr = f(c + h * node[n]);
    k += kronrod_weight[n] * (fl + fr);
    m += kronrod_weight[n] * (std::abs(fl) + std::abs(fr));
    if (n % 2 == 1) g += gauss_weight[n / 2] * (fl + fr);
  }
  return {k * h, std::abs((k - g) * h), m * std::abs(h)};
}

// noise: the integrand's absolute round-off, so that noise * |b - a| bounds what bisection can reach.
template <class F>
double refine(const F& f, double a, double b, const Estimate& e, double tol, double noise, int depth) {
  // Done at the tolerance, at the depth limit, or where the estimate is down to the integrand's
  // round-off (bisecting further would only split noise, exponentially often).
  const double floor = std::max(64 * 2.2e-16 * e.magnitude, noise * std::abs(b - a));
  if (e.error <= tol || depth == 0 || e.error <= floor) return e.kronrod;
  const double c = 0.5 * (a + b);
  const Estimate left = rule(f, a, c), right = rule(f, c, b);
  // Accept the halves at once when together they already meet the tolerance.
  if (left.error + right.error <= tol) return left.kronrod + right.kronrod;
  return refine(f, a, c, left, 0.5 * tol, noise, depth - 1) + refine(f, c, b, right, 0.5 * tol, noise, depth - 1);
}
}  // namespace gauss_kronrod

// The integral of f over [a, b] to about rel_tol times its magnitude, or to the round-off `noise` of f
// (an absolute bound on the error of its values, when they come from cancelling terms) times b - a;
// bisection down to 2^-depth of the interval. f must be finite inside (a, b); integrable end-point
// singularities are best removed by a substitution first (integrate_from_singular_end).
template <class F>
double integrate_adaptive(const F& f, double a, double b, double rel_tol = 1e-14, double noise = 0, int depth = 48) {
  if (a == b) return 0;
  const auto e = gauss_kronrod::rule(f, a, b);
  const double tol = rel_tol * std::abs(e.kronrod) + 1e-300;
  return gauss_kronrod::refine(f, a, b, e, tol, noise, depth);
}

// The same for f with an integrable (logarithmic or weaker) singularity at x = a: substituting
// x = a + (b - a) t^3 turns f ~ ln|x - a| into 3 t^2 ln t, which the bisection resolves like a smooth
// function.
template <class F>
double integrate_from_singular_end(const F& f, double a, double b, double rel_tol = 1e-14, double noise = 0) {
  const double w = b - a;
  auto g = [&](double t) { return t == 0 ? 0.0 : 3 * w * t * t * f(a + w * t * t * t); };
  return integrate_adaptive(g, 0.0, 1.0, rel_tol, 3 * std::abs(w) * noise);
}

}  // namespace diskgrav
