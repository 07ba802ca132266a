// Gauss–Legendre rules on [-1, 1] with 4, 6, 8 and 16 points, computed once: the quadrature under
// every cell and sector average of the analytic disks.
#pragma once
#include <array>

namespace diskgrav::analytic {

struct GaussRule {
  int n = 0;
  std::array<double, 16> x{}, w{};
};

// The n-point rule, n in {4, 6, 8, 16} (thread-safe static initialisation).
const GaussRule& gauss_rule(int n);

}  // namespace diskgrav::analytic
