// Integrals of one radial profile over a rectangle (exact, by Green's theorem along its edges), and
// the choice between that and a plain tensor Gauss rule (the distance to the profile's singularities).
#pragma once
#include "radial_profile.hpp"

namespace diskgrav::analytic {

// int int sigma dA over [X0, X1] x [Y0, Y1], coordinates relative to the profile's centre.
double green_rect(const Profile& P, double X0, double X1, double Y0, double Y1);
// Mass of the profile outside the rectangle (relative coordinates), without cancellation when the
// centre is inside.
double mass_outside_rect(const Profile& P, double X0, double X1, double Y0, double Y1);

// Minimal and maximal distance from the centre to the rectangle.
struct RadialRange {
  double rmin2, rmax2;
};
RadialRange radial_range(double X0, double X1, double Y0, double Y1);

// Distance from the radial range [rmin, rmax] to the nearest singularity of the profile.
double singular_distance(const Profile& P, double rmin2, double rmax2);
// Tensor Gauss–Legendre order (4, 6 or 8) for a cell of width w whose nearest singularity is d away;
// 0 where no fixed rule suffices (integrate exactly along the edges instead).
int gauss_order(double d, double w);

}  // namespace diskgrav::analytic
