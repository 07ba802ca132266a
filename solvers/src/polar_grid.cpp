// Validation and names of the polar solver's grids.
#include "diskgrav/polar_grid.hpp"

#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

RadialSpacing parse_radial_spacing(std::string_view name) {
  if (name == "uniform") return RadialSpacing::uniform;
  if (name == "log") return RadialSpacing::logarithmic;
  throw InputError("unknown radial spacing '" + std::string(name) + "' (known: uniform, log)");
}

std::string_view radial_spacing_name(RadialSpacing s) { return s == RadialSpacing::uniform ? "uniform" : "log"; }

CylindricalGrid PolarGrid::cylindrical() const {
  if (is_log()) throw InputError("a logarithmic polar grid is not a cylindrical grid");
  return {nr, nphi, hr};
}

void PolarGrid::validate() const {
  if (nr < 3) throw InputError("polar grid nr = " + std::to_string(nr) + " is below the minimum 3");
  if (nphi < 4 || nphi % 2 != 0)
    throw InputError("polar grid nphi = " + std::to_string(nphi) + " must be even and at least 4");
  if (!is_log()) {
    if (!(hr > 0 && std::isfinite(hr)))
      throw InputError("polar grid spacing hr = " + std::to_string(hr) + " is not positive and finite");
    return;
  }
  if (!(r0 > 0 && std::isfinite(r0)))
    throw InputError("log-polar inner radius r0 = " + std::to_string(r0) + " is not positive and finite");
  if (!(q > 1 && std::isfinite(q) && std::isfinite(radius())))
    throw InputError("log-polar ratio q = " + std::to_string(q) + " must exceed 1 (outer radius above r0)");
}

}  // namespace diskgrav
