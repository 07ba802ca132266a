// Exact integrals of a radial profile over rectangles, and the Gauss order for the cells far from its
// singularities.
//
// Every named disk is a sum of axisymmetric profiles, each about its own centre. That is what makes
// the averages exact: for a radial profile with enclosed mass S(r) = int_0^r sigma s ds (per 2 pi),
// div(S(rho) rho_vec / rho^2) = sigma, so by Green's theorem a cell's integral of sigma is a line
// integral of S(rho)/rho^2 (rho_vec . n) over the cell's four edges. S is one order smoother than
// sigma, and along an edge the places where it is not analytic (where the edge crosses a rim, the
// foot of the perpendicular from the centre) are known in closed form, so a graded Gauss rule with a
// substitution at the crossings integrates it to rounding error. Cells far from any rim or cusp use
// a plain tensor Gauss–Legendre rule on sigma instead, with the order chosen from the distance to
// the nearest singularity (the Bernstein-ellipse bound).
#include "profile_cubature.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "graded_integral.hpp"

namespace diskgrav::analytic {

namespace {

// int_{ta}^{tb} F(p^2 + t^2) / (p^2 + t^2) dt along an edge whose line passes at distance |p| from
// the centre, t measured from the foot of the perpendicular; F = S (inner form) or -T (outer
// form). The edge meets rim r where t = -+sqrt(r^2 - p^2); a singular r^2 <= 0 sits off the line at
// t = +-i sqrt(p^2 - r^2), nearest the foot t = 0, which is therefore a breakpoint too.
double edge_integral(const Profile& P, bool inner, double p2, double ta, double tb) {
  Singularities branch, cplx;
  auto add = [&](double r2) {
    const double D = r2 - p2;
    if (D > 0) {
      const double t = std::sqrt(D);
      branch.add(t, 0);
      branch.add(-t, 0);
    } else if (D == 0) {
      branch.add(0, 0);  // tangent: a double crossing at the foot
    } else {
      cplx.add(0, std::sqrt(-D));
    }
  };
  for (double r2 : P.singular_r2) add(r2);
  if (!inner) add(0.0);  // T / rho^2 has a pole at the centre
  const double sup2 = P.support * P.support, hole2 = P.hole * P.hole;
  auto f = [&](double t) {
    const double r2 = p2 + t * t;
    return (inner ? P.inner(r2) : -P.outer(r2)) / r2;
  };
  // Pieces lie on one side of the foot, so rho is monotone on each: zero pieces are detected from
  // the nearer end (outer form beyond the support, inner form inside the hole).
  auto skip = [&](double l, double r) {
    const double near2 = p2 + (l >= 0 ? l * l : (r <= 0 ? r * r : 0.0));
    const double far2 = p2 + std::max(l * l, r * r);
    return (!inner && near2 >= sup2) || (inner && far2 <= hole2);
  };
  const double max_len = 1.5 * P.scale;
  if (!(ta < 0 && tb > 0)) return integral_with_breaks(f, ta, tb, branch, cplx, max_len, skip);
  // The foot inside the edge: integrate its two sides separately so it is an end of both.
  return integral_with_breaks(f, ta, 0.0, branch, cplx, max_len, skip) +
         integral_with_breaks(f, 0.0, tb, branch, cplx, max_len, skip);
}

}  // namespace

// int int sigma dA over [X0, X1] x [Y0, Y1] (coordinates relative to the profile's centre), as the
// flux of F = S(rho) rho_vec / rho^2 out of the rectangle (edge normals counter-clockwise:
// bottom -Y0, right X1, top Y1, left -X0 times the edge integrals). Far from the centre, where S is
// close to the total, the outer form F = -T rho_vec / rho^2 (valid when the centre is outside the
// rectangle) keeps the integrands as small as the result.
double green_rect(const Profile& P, double X0, double X1, double Y0, double Y1) {
  const bool contains = X0 <= 0 && X1 >= 0 && Y0 <= 0 && Y1 >= 0;
  const double xm = 0.5 * (X0 + X1), ym = 0.5 * (Y0 + Y1), rm2 = xm * xm + ym * ym;
  const bool inner = contains || P.inner(rm2) <= P.outer(rm2);
  double sum = 0;
  if (Y0 != 0) sum -= Y0 * edge_integral(P, inner, Y0 * Y0, X0, X1);
  if (Y1 != 0) sum += Y1 * edge_integral(P, inner, Y1 * Y1, X0, X1);
  if (X1 != 0) sum += X1 * edge_integral(P, inner, X1 * X1, Y0, Y1);
  if (X0 != 0) sum -= X0 * edge_integral(P, inner, X0 * X0, Y0, Y1);
  return sum;
}

// Mass of the profile outside the rectangle (relative coordinates). With the centre strictly
// inside, it is the (positive) flux of T rho_vec / rho^2 out of the rectangle: no cancellation.
double mass_outside_rect(const Profile& P, double X0, double X1, double Y0, double Y1) {
  if (X0 < 0 && X1 > 0 && Y0 < 0 && Y1 > 0) {
    return -(-Y0 * edge_integral(P, false, Y0 * Y0, X0, X1) + Y1 * edge_integral(P, false, Y1 * Y1, X0, X1) +
             X1 * edge_integral(P, false, X1 * X1, Y0, Y1) - X0 * edge_integral(P, false, X0 * X0, Y0, Y1));
  }
  return 2 * kPi * P.total() - green_rect(P, X0, X1, Y0, Y1);
}

RadialRange radial_range(double X0, double X1, double Y0, double Y1) {
  const double dx = X0 > 0 ? X0 : (X1 < 0 ? -X1 : 0.0), dy = Y0 > 0 ? Y0 : (Y1 < 0 ? -Y1 : 0.0);
  const double fx = std::max(std::abs(X0), std::abs(X1)), fy = std::max(std::abs(Y0), std::abs(Y1));
  return {dx * dx + dy * dy, fx * fx + fy * fy};
}

// Distance from the radial range [rmin, rmax] to the nearest singularity of the profile: a rim's
// distance, sqrt(rmin^2 - r2) for a singular r2 <= 0 (a pole at R^2 = r2 lies that far from the
// real plane), or the scale of an entire sigma.
double singular_distance(const Profile& P, double rmin2, double rmax2) {
  double d = P.scale;
  const double rmin = std::sqrt(rmin2), rmax = std::sqrt(rmax2);
  for (double r : P.rims) d = std::min(d, r < rmin ? rmin - r : (r > rmax ? r - rmax : 0.0));
  for (double r2 : P.singular_r2)
    if (r2 <= 0) d = std::min(d, std::sqrt(rmin2 - r2));
  return d;
}

// Tensor Gauss–Legendre order for a cell of width w whose nearest singularity is d away: the
// n-point error falls like rho^(-2n) with rho = z + sqrt(z^2 - 1), z = 1 + 2 d / w, and the
// thresholds below keep it under ~1e-15 of sigma (checked in the tests at cells down to 1/2048 of
// the extent). 0: no fixed rule suffices; integrate exactly along the edges instead.
int gauss_order(double d, double w) {
  const double q = d / w;
  if (q >= 18) return 4;
  if (q >= 4) return 6;
  if (q >= 2.5) return 8;
  return 0;
}

}  // namespace diskgrav::analytic
