// In-plane accelerations from a Cartesian potential by second-order differences, shared by the serial
// solver (all rows) and the distributed one (its slab, with a halo of two rows from its neighbours).
#pragma once
#include "diskgrav/grid.hpp"

namespace diskgrav {

// g = -grad Phi on the rows [j_begin, j_end) of grid g: central differences inside, one-sided
// three-point ones at the grid's edges. f holds rows f_row0 .. (at least rows j_begin - 2 .. j_end + 1
// that lie on the grid), a[(j - f_row0) nx + i]; gx and gy receive rows j_begin .. j_end - 1.
void difference_rows(const CartesianGrid& g, const double* f, int f_row0, int j_begin, int j_end, double* gx,
                     double* gy, int threads);

}  // namespace diskgrav
