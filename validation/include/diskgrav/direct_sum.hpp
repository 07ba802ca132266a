// Direct summation of the discrete sum Phi(x_p) = -sum_s q_s K(x_p - x_s), O(N^2) in cells, threaded:
// the exactness reference of the convolution (docs/method.md §2.2), for small grids.
#pragma once
#include <span>
#include <vector>

#include "diskgrav/green_kernel.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

struct DirectSum {
  std::vector<double> phi, gx, gy;  // on the grid's cells, a[j*nx + i]
};

// sigma on the grid's cells; charges q = sigma hx hy; forces with the kernel's force kernel.
DirectSum direct_sum(const CartesianGrid& grid, const KernelSpec& kernel, std::span<const double> sigma);

}  // namespace diskgrav
