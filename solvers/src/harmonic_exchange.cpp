// Assignment of angular harmonics to the parts of a distributed cylindrical solve.
#include "diskgrav/harmonic_exchange.hpp"

#include <algorithm>
#include <numeric>

namespace diskgrav {

std::vector<int> assign_harmonics(std::span<const double> cost, int parts) {
  const std::size_t n = cost.size(), cap = (n + parts - 1) / parts;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<double> load(parts, 0.0);
  std::vector<std::size_t> count(parts, 0);
  std::vector<int> owner(n, 0);
  for (std::size_t m : order) {
    int best = -1;
    for (int p = 0; p < parts; ++p)
      if (count[p] < cap && (best < 0 || load[p] < load[best])) best = p;
    owner[m] = best;
    load[best] += cost[m];
    ++count[best];
  }
  return owner;
}

}  // namespace diskgrav
