// The polar solver's kernels: the closed-form radial primitive of 1/|x - x'| and the adaptive angular
// integral of it (see the header and docs/polar-solver.md "The cell-integrated kernel").
#include "diskgrav/polar_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "diskgrav/error.hpp"
#include "diskgrav/quadrature.hpp"

namespace diskgrav {

namespace {
constexpr double pi = std::numbers::pi;

// The radial primitive d + r c ln(r' - r c + d) at one r', its logarithm written without cancellation:
// where u = r' - r c < 0 the argument is r^2 sin^2(psi) / (d - u), so ln = 2 ln(r |sin psi|) - ln(d - u)
// and `singular` says that the 2 ln(r |sin psi|) term belongs to it (the caller adds it once, so the
// two radii's terms cancel exactly where both have it).
struct RadialPrimitive {
  double d = 0, log = 0;
  int singular = 0;
};

RadialPrimitive primitive(double r, double rp, double c, double half_sin) {
  // d^2 = (r - r')^2 + 4 r r' sin^2(psi / 2): no cancellation when x' is near x.
  const double d = std::sqrt((r - rp) * (r - rp) + 4 * r * rp * half_sin * half_sin);
  const double u = rp - r * c;
  if (u >= 0) return {d, std::log(u + d), 0};
  return {d, -std::log(d - u), 1};
}

// The radial integral from ra to rb at angle psi: the integrand of the angular quadrature.
double radial_integral(double r, double ra, double rb, double psi) {
  const double c = std::cos(psi), hs = std::sin(0.5 * psi);
  const RadialPrimitive a = primitive(r, ra, c, hs), b = primitive(r, rb, c, hs);
  double log = b.log - a.log;
  if (b.singular != a.singular) log += (b.singular - a.singular) * 2 * std::log(r * std::abs(std::sin(psi)));
  return (b.d - a.d) + r * c * log;
}

// The angular integral over [pa, pb] with no multiple of 2 pi inside except possibly 0.
double angular_integral(double r, double ra, double rb, double pa, double pb) {
  auto f = [&](double psi) { return radial_integral(r, ra, rb, psi); };
  // The primitive's terms are of size (r + rb) (2 + |ln(r + rb)|) and cancel for a far cell (to
  // (rb - ra) / |x - x'| of their size): the round-off the quadrature can resolve.
  const double noise = 64 * 2.2e-16 * (r + rb) * (2 + std::abs(std::log(r + rb)));
  // The integrand is even in psi; its only singularity (logarithmic, when ra < r < rb, else a peak
  // of width |r - r_edge| / r) is at psi = 0, so an interval touching 0 is integrated from there.
  constexpr double rel = 1e-14;
  if (pa < 0 && pb > 0)
    return integrate_from_singular_end(f, 0.0, -pa, rel, noise) + integrate_from_singular_end(f, 0.0, pb, rel, noise);
  if (pa == 0) return integrate_from_singular_end(f, 0.0, pb, rel, noise);
  if (pb == 0) return integrate_from_singular_end(f, 0.0, -pa, rel, noise);
  return integrate_adaptive(f, pa, pb, rel, noise);
}

// Squared distance of (r, 0) and rs (cos psi, sin psi), without cancellation.
double distance2(double r, double rs, double psi) {
  const double hs = std::sin(0.5 * psi);
  return (r - rs) * (r - rs) + 4 * r * rs * hs * hs;
}
}  // namespace

PolarKernel parse_polar_kernel(std::string_view name) {
  for (PolarKernel k : {PolarKernel::cell, PolarKernel::plummer_rr, PolarKernel::plummer})
    if (polar_kernel_name(k) == name) return k;
  throw InputError("unknown polar kernel '" + std::string(name) + "' (known: cell, plummer-rr, plummer)");
}

std::string_view polar_kernel_name(PolarKernel k) {
  switch (k) {
    case PolarKernel::cell: return "cell";
    case PolarKernel::plummer_rr: return "plummer-rr";
    case PolarKernel::plummer: return "plummer";
  }
  return "?";
}

void PolarKernelSpec::validate() const {
  if (kind == PolarKernel::cell) return;
  if (!(softening > 0 && std::isfinite(softening)))
    throw InputError("the " + std::string(polar_kernel_name(kind)) + " kernel needs a positive finite softening, got " +
                     std::to_string(softening));
}

std::string PolarKernelSpec::describe() const {
  if (kind == PolarKernel::cell) return "cell";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s %s=%.6g", std::string(polar_kernel_name(kind)).c_str(),
                kind == PolarKernel::plummer_rr ? "c" : "eps", softening);
  return buf;
}

double sector_integral(double r, double ra, double rb, double pa, double pb) {
  // Move the interval's centre into [-pi, pi): the integrand is 2 pi periodic.
  const double shift = 2 * pi * std::floor((0.5 * (pa + pb) + pi) / (2 * pi));
  return angular_integral(r, ra, rb, pa - shift, pb - shift);
}

double polar_kernel_weight(const PolarKernelSpec& k, double r, double ra, double rb, double rs, double pa, double pb) {
  if (k.kind == PolarKernel::cell) return sector_integral(r, ra, rb, pa, pb);
  const double area = 0.5 * (rb - ra) * (rb + ra) * (pb - pa);
  const double eps2 = k.kind == PolarKernel::plummer_rr ? k.softening * k.softening * r * rs : k.softening * k.softening;
  return area / std::sqrt(distance2(r, rs, 0.5 * (pa + pb)) + eps2);
}

}  // namespace diskgrav
