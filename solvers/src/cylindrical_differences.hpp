// In-plane accelerations from a potential on a cylindrical grid by second-order differences.
#pragma once
#include "diskgrav/grid.hpp"

namespace diskgrav {

// g = -grad Phi of f (a[k*nr + i]) into gr and gphi, same layout.
void cylindrical_differences(const CylindricalGrid& grid, const double* f, double* gr, double* gphi, int threads);

}  // namespace diskgrav
