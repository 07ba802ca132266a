// The AnalyticDisk defaults: cell and sector averages by adaptive cubature, for disks that describe
// no structure of their own (the named disks, composed of radial profiles, average exactly:
// composed_disk.cpp).
#include "diskgrav/analytic_disk.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gauss_rule.hpp"

namespace diskgrav {
namespace {

using analytic::gauss_rule;
using analytic::GaussRule;

// Generic adaptive cubature for disks that describe no structure (the base-class default): a tensor
// 8-point Gauss rule compared against the sum over the four quarters, quartering where they differ.

template <class F>
double gauss8(const F& f, double xa, double xb, double ya, double yb) {
  const GaussRule& g = gauss_rule(8);
  const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb), hx = 0.5 * (xb - xa), hy = 0.5 * (yb - ya);
  double s = 0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) s += g.w[i] * g.w[j] * f(xm + hx * g.x[i], ym + hy * g.x[j]);
  return s * hx * hy;
}

template <class F>
double adaptive_cubature(const F& f, double xa, double xb, double ya, double yb, double whole, double tol,
                         int depth) {
  const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb);
  const double q[4] = {gauss8(f, xa, xm, ya, ym), gauss8(f, xm, xb, ya, ym), gauss8(f, xa, xm, ym, yb),
                       gauss8(f, xm, xb, ym, yb)};
  const double parts = q[0] + q[1] + q[2] + q[3];
  if (std::abs(parts - whole) <= tol || depth >= 10) return parts;
  return adaptive_cubature(f, xa, xm, ya, ym, q[0], tol / 2, depth + 1) +
         adaptive_cubature(f, xm, xb, ya, ym, q[1], tol / 2, depth + 1) +
         adaptive_cubature(f, xa, xm, ym, yb, q[2], tol / 2, depth + 1) +
         adaptive_cubature(f, xm, xb, ym, yb, q[3], tol / 2, depth + 1);
}

template <class F>
double adaptive_mean(const F& f, double xa, double xb, double ya, double yb) {
  const double whole = gauss8(f, xa, xb, ya, yb);
  return adaptive_cubature(f, xa, xb, ya, yb, whole, 1e-13 * std::abs(whole) + 1e-300, 0);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// AnalyticDisk defaults.

double AnalyticDisk::phi3d(double, double, double) const {
  throw std::logic_error("phi3d not available for " + name());
}

double AnalyticDisk::cell_average(double xa, double xb, double ya, double yb) const {
  if (!(xb > xa && yb > ya)) throw std::invalid_argument("cell_average needs xa < xb and ya < yb");
  auto f = [this](double x, double y) { return sigma(x, y); };
  return adaptive_mean(f, xa, xb, ya, yb) / ((xb - xa) * (yb - ya));
}

double AnalyticDisk::sector_average(double ra, double rb, double pa, double pb) const {
  if (!(ra >= 0 && rb > ra && pb > pa)) throw std::invalid_argument("sector_average needs 0 <= ra < rb, pa < pb");
  auto f = [this](double r, double p) { return sigma(r * std::cos(p), r * std::sin(p)) * r; };
  return adaptive_mean(f, ra, rb, pa, pb) / (0.5 * (pb - pa) * (rb - ra) * (rb + ra));
}

}  // namespace diskgrav
