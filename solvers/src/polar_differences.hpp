// In-plane accelerations from a potential on the log-polar grid by second-order differences (the
// uniform grid uses cylindrical_differences.hpp).
#pragma once
#include "diskgrav/polar_grid.hpp"

namespace diskgrav {

// g = -grad Phi of f (a[k*nr + i]) into gr and gphi: g_r = -(1 / (r_i ln q)) dPhi/du with u the ring
// index (target points equally spaced in ln r), central inside and one-sided with three points at
// rings 0 and nr - 1; g_phi = -(1 / r_i) dPhi/dphi central and periodic.
void log_polar_differences(const PolarGrid& grid, const double* f, double* gr, double* gphi, int threads);

}  // namespace diskgrav
