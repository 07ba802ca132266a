// Gauss–Legendre nodes and weights by Newton's iteration on the Legendre recurrence.
#include "gauss_rule.hpp"

#include <cmath>
#include <numbers>

namespace diskgrav::analytic {

// Newton's iteration on the Legendre recurrence; nodes and weights to rounding error.
namespace {

GaussRule make_gauss_rule(int n) {
  GaussRule r;
  r.n = n;
  for (int i = 0; i < n / 2; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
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

}  // namespace

const GaussRule& gauss_rule(int n) {
  static const std::array<GaussRule, 17> rules = [] {
    std::array<GaussRule, 17> r{};
    for (int k : {4, 6, 8, 16}) r[k] = make_gauss_rule(k);
    return r;
  }();
  return rules[n];
}

}  // namespace diskgrav::analytic
