// The polar solver's cell-integrated kernel against independent references: the singular self cell
// against an adaptive quadrature of the distance to the cell's boundary seen from the target, and
// regular cells against a plain 2D Gauss-Kronrod cubature of 1/|x - x'|.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/polar_kernel.hpp"
#include "diskgrav/quadrature.hpp"

namespace diskgrav {
namespace {

constexpr double pi = std::numbers::pi;

struct Sector {
  double ra, rb, pa, pb;
};

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Distance from (r, 0), inside the sector, to its boundary along the direction theta: the nearest
// exit through the outer arc, the inner arc or one of the two radial sides.
double exit_distance(double r, const Sector& s, double theta) {
  const double dx = std::cos(theta), dy = std::sin(theta), pd = r * dx;
  double best = std::numeric_limits<double>::infinity();
  auto on_arc = [&](double t) {
    const double ang = std::atan2(0 + t * dy, r + t * dx);
    return ang >= s.pa - 1e-15 && ang <= s.pb + 1e-15;
  };
  const double outer = -pd + std::sqrt(pd * pd + s.rb * s.rb - r * r);
  if (on_arc(outer)) best = std::min(best, outer);
  const double disc = pd * pd - (r * r - s.ra * s.ra);
  if (s.ra > 0 && disc >= 0)
    for (double t : {-pd - std::sqrt(disc), -pd + std::sqrt(disc)})
      if (t > 0 && on_arc(t)) best = std::min(best, t);
  for (double alpha : {s.pa, s.pb}) {
    const double ux = std::cos(alpha), uy = std::sin(alpha), den = cross(dx, dy, ux, uy);
    if (den == 0) continue;
    const double t = -cross(r, 0, ux, uy) / den;
    const double along = (r + t * dx) * ux + (t * dy) * uy;
    if (t > 0 && along >= s.ra - 1e-15 && along <= s.rb + 1e-15) best = std::min(best, t);
  }
  return best;
}

// int over the cell of dA / |x - x'| = int_0^{2 pi} R(theta) dtheta in polar coordinates about x,
// split where R has kinks or jumps: the directions of the corners and of the inner arc's tangents.
double ray_reference(double r, const Sector& s) {
  std::vector<double> cut;
  for (double rr : {s.ra, s.rb})
    for (double a : {s.pa, s.pb}) cut.push_back(std::atan2(rr * std::sin(a), rr * std::cos(a) - r));
  if (s.ra > 0)
    for (double sign : {-1.0, 1.0}) {
      const double alpha = sign * std::acos(s.ra / r);
      cut.push_back(std::atan2(s.ra * std::sin(alpha), s.ra * std::cos(alpha) - r));
    }
  for (double& c : cut) c = c < 0 ? c + 2 * pi : c;
  cut.push_back(0);
  cut.push_back(2 * pi);
  std::sort(cut.begin(), cut.end());
  double sum = 0;
  for (std::size_t n = 0; n + 1 < cut.size(); ++n)
    sum += integrate_adaptive([&](double t) { return exit_distance(r, s, t); }, cut[n], cut[n + 1], 1e-15);
  return sum;
}

TEST(PolarKernel, SingularSelfCellMatchesRayQuadrature) {
  // Uniform rings (the axis ring, an inner and an outer one) and a log-polar ring at its geometric
  // centre, each with its target point on the cell's mid angle.
  const double h = 2 * pi / 64, q = std::pow(100.0, 1.0 / 64);
  const struct {
    double r;
    Sector s;
  } cases[] = {{0.5, {0, 1, -h / 2, h / 2}},          {2.5, {2, 3, -h / 2, h / 2}},
               {40.5, {40, 41, -h / 2, h / 2}},       {std::sqrt(q), {1, q, -h / 2, h / 2}},
               {1.5, {1, 2, -pi / 8, pi / 8}}};
  for (const auto& c : cases) {
    const double ref = ray_reference(c.r, c.s);
    const double got = sector_integral(c.r, c.s.ra, c.s.rb, c.s.pa, c.s.pb);
    EXPECT_LE(std::abs(got - ref), 1e-12 * std::abs(ref)) << "r = " << c.r << " ref " << ref << " got " << got;
  }
}

TEST(PolarKernel, RegularCellsMatchCubature) {
  const double h = 2 * pi / 32;
  const struct {
    double r;
    Sector s;
  } cases[] = {{3.5, {4, 5, -h / 2, h / 2}}, {3.5, {3, 4, h / 2, 3 * h / 2}}, {0.5, {5, 6, 2.0, 2.0 + h}},
               {7.5, {0, 1, pi - h / 2, pi + h / 2}}};
  for (const auto& c : cases) {
    auto inner = [&](double psi) {
      return integrate_adaptive(
          [&](double rp) { return rp / std::sqrt(c.r * c.r + rp * rp - 2 * c.r * rp * std::cos(psi)); }, c.s.ra,
          c.s.rb, 1e-15);
    };
    const double ref = integrate_adaptive(inner, c.s.pa, c.s.pb, 1e-15);
    const double got = sector_integral(c.r, c.s.ra, c.s.rb, c.s.pa, c.s.pb);
    EXPECT_LE(std::abs(got - ref), 1e-12 * std::abs(ref)) << "r = " << c.r;
  }
}

TEST(PolarKernel, PeriodicInAngle) {
  const double a = sector_integral(2.5, 3, 4, 0.3, 0.5), b = sector_integral(2.5, 3, 4, 0.3 + 2 * pi, 0.5 + 2 * pi);
  EXPECT_LE(std::abs(a - b), 1e-13 * a);
}

TEST(PolarKernel, SoftenedKernelsNeedSoftening) {
  EXPECT_THROW((PolarKernelSpec{PolarKernel::plummer_rr, 0}.validate()), InputError);
  EXPECT_THROW((PolarKernelSpec{PolarKernel::plummer, -1}.validate()), InputError);
  EXPECT_THROW(parse_polar_kernel("gaussian"), InputError);
  EXPECT_NO_THROW((PolarKernelSpec{PolarKernel::plummer, 0.1}.validate()));
}

}  // namespace
}  // namespace diskgrav
