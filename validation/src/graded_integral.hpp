// One-dimensional graded Gauss–Legendre integration of a function whose singularities are known
// (real branch points and complex poles): breakpoints and a square-root substitution at the real
// ones, pieces graded towards all of them, 16 points per piece.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "gauss_rule.hpp"

namespace diskgrav::analytic {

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

}  // namespace diskgrav::analytic
