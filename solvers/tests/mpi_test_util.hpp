// Helpers of the MPI tests: global comparisons, so every rank reaches the same verdict (an assertion
// that fails on one rank only would leave the others waiting in the next collective).
#pragma once
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

namespace diskgrav {

// max |a - b| over all ranks' pieces / max |b| over all ranks.
inline double global_rel_diff(std::span<const double> a, std::span<const double> b, MPI_Comm comm = MPI_COMM_WORLD) {
  double m[2] = {0, 0};
  for (std::size_t i = 0; i < a.size(); ++i) {
    m[0] = std::max(m[0], std::abs(a[i] - b[i]));
    m[1] = std::max(m[1], std::abs(b[i]));
  }
  MPI_Allreduce(MPI_IN_PLACE, m, 2, MPI_DOUBLE, MPI_MAX, comm);
  return m[1] > 0 ? m[0] / m[1] : m[0];
}

// The same pseudo-random values in [0, 1) on every rank.
inline std::vector<double> uniform_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

}  // namespace diskgrav
