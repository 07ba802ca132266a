// Validation of grid descriptions: every problem named in one line.
#include "diskgrav/grid.hpp"

#include <cmath>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace {
void require_spacing(const char* name, double h) {
  if (!std::isfinite(h) || h <= 0)
    throw InputError(std::string("grid spacing ") + name + " = " + std::to_string(h) +
                     " is not positive and finite");
}
void require_cells(const char* name, int n, int minimum) {
  if (n < minimum)
    throw InputError(std::string("grid size ") + name + " = " + std::to_string(n) +
                     " is below the minimum " + std::to_string(minimum));
}
}  // namespace

void CartesianGrid::validate() const {
  require_cells("nx", nx, 3);
  require_cells("ny", ny, 3);
  require_spacing("hx", hx);
  require_spacing("hy", hy);
  if (!std::isfinite(x0) || !std::isfinite(y0)) throw InputError("grid corner x0, y0 is not finite");
}

void CylindricalGrid::validate() const {
  require_cells("nr", nr, 3);
  require_cells("nphi", nphi, 4);
  require_spacing("hr", hr);
}

}  // namespace diskgrav
