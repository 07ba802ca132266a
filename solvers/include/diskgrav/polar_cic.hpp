// Cloud-in-cell stencils on the polar grids: on the uniform grid the cylindrical CIC itself
// (cylindrical_cic.hpp); on the log grid linear weights in ln r between ring target points r0 q^(i+1/2)
// and in phi (periodic), with the ring inside the first target point, r0 <= r < r0 q^(1/2), all on
// ring 0. Deposit and interpolation use the same stencil (docs/polar-solver.md "Deposit").
#pragma once
#include <optional>

#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/polar_grid.hpp"

namespace diskgrav {

// The stencil of (x, y), or nothing beyond the outermost target point, inside the log grid's inner
// edge r0 (polar_inside_hole) or for a non-finite point.
std::optional<CylindricalStencil> polar_cic_stencil(const PolarGrid& g, double x, double y);

// Whether (x, y) lies in the log grid's central hole r < r0 (never on the uniform grid).
bool polar_inside_hole(const PolarGrid& g, double x, double y);

}  // namespace diskgrav
