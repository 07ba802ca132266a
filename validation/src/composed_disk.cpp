// The composed disks: sums of radial profiles with their own centres, averaged exactly per component
// (a tensor Gauss rule far from a profile's singularities, its edge integrals near them).
#include "composed_disk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "gauss_rule.hpp"
#include "graded_integral.hpp"
#include "profile_cubature.hpp"

namespace diskgrav::analytic {

ComposedDisk::ComposedDisk(std::string name, double extent, std::vector<Component> parts, std::string description)
    : name_(std::move(name)), extent_(extent), parts_(std::move(parts)), description_(std::move(description)) {
  if (parts_.empty() || parts_.size() > 16) throw std::logic_error("a disk needs 1 to 16 components");
  if (description_.empty()) description_ = parts_.front().profile->describe();
}

bool ComposedDisk::has_potential() const {
  return std::all_of(parts_.begin(), parts_.end(), [](const Component& c) { return c.profile->has_potential(); });
}

double ComposedDisk::sigma(double x, double y) const {
  double s = 0;
  for (const Component& c : parts_) {
    const double dx = x - c.cx, dy = y - c.cy;
    s += c.profile->sigma(dx * dx + dy * dy);
  }
  return s;
}

double ComposedDisk::phi(double x, double y) const {
  require_potential("phi");
  double p = 0;
  for (const Component& c : parts_) {
    const double dx = x - c.cx, dy = y - c.cy;
    p += c.profile->phi(std::sqrt(dx * dx + dy * dy));
  }
  return p;
}

// g = -sum dPhi_c/dR (x - x_c)/R per component (zero at a component's own centre).
Vec2 ComposedDisk::accel(double x, double y) const {
  require_potential("accel");
  Vec2 g;
  for (const Component& c : parts_) {
    const double dx = x - c.cx, dy = y - c.cy, r = std::sqrt(dx * dx + dy * dy);
    if (r == 0) continue;
    const double f = -c.profile->dphi_dr(r) / r;  // infinite on the uniform disk's rim
    if (dx != 0) g.x += f * dx;
    if (dy != 0) g.y += f * dy;
  }
  return g;
}

double ComposedDisk::phi3d(double x, double y, double z) const {
  for (const Component& c : parts_)
    if (!c.profile->has_phi3d()) return AnalyticDisk::phi3d(x, y, z);
  double p = 0;
  for (const Component& c : parts_) p += c.profile->phi3d(std::hypot(x - c.cx, y - c.cy), z);
  return p;
}

double ComposedDisk::mass() const {
  double m = 0;
  for (const Component& c : parts_) m += 2 * kPi * c.profile->total();
  return m;
}

double ComposedDisk::support_radius() const {
  double r = 0;
  for (const Component& c : parts_) r = std::max(r, std::hypot(c.cx, c.cy) + c.profile->support);
  return r;
}

double ComposedDisk::mass_outside_extent() const {
  const double L = extent_;
  double out = 0;
  for (const Component& c : parts_) out += mass_outside_rect(*c.profile, -L - c.cx, L - c.cx, -L - c.cy, L - c.cy);
  return std::max(0.0, out) / mass();
}

bool ComposedDisk::smooth() const {
  return std::all_of(parts_.begin(), parts_.end(), [](const Component& c) { return c.profile->smooth; });
}

void ComposedDisk::require_potential(const char* what) const {
  if (!has_potential())
    throw std::logic_error(std::string(what) + " not available for " + name_ + " (density only)");
}

// Mean of sigma over the cell: per component, nothing (outside its support), a tensor Gauss rule
// (far from its singularities; one shared rule for all such components), or the exact edge
// integral (cells on or near a rim or cusp, or too wide for the profile's scale).
double ComposedDisk::cell_average(double xa, double xb, double ya, double yb) const {
  if (!(xb > xa && yb > ya)) throw std::invalid_argument("cell_average needs xa < xb and ya < yb");
  const double hx = xb - xa, hy = yb - ya, w = std::max(hx, hy);
  double integral = 0;
  std::uint32_t gauss_parts = 0;
  int n = 0;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    const Component& c = parts_[k];
    const Profile& P = *c.profile;
    const double X0 = xa - c.cx, X1 = xb - c.cx, Y0 = ya - c.cy, Y1 = yb - c.cy;
    const RadialRange rr = radial_range(X0, X1, Y0, Y1);
    if (rr.rmin2 >= P.support * P.support || rr.rmax2 <= P.hole * P.hole) continue;
    const int order = gauss_order(singular_distance(P, rr.rmin2, rr.rmax2), w);
    if (order == 0) {
      integral += green_rect(P, X0, X1, Y0, Y1);
    } else {
      gauss_parts |= 1u << k;
      n = std::max(n, order);
    }
  }
  double gauss = 0;
  if (gauss_parts) {
    const GaussRule& g = gauss_rule(n);
    const double xm = 0.5 * (xa + xb), ym = 0.5 * (ya + yb);
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      if (!(gauss_parts & (1u << k))) continue;
      const Component& c = parts_[k];
      const Profile& P = *c.profile;
      double dx[16], dy[16];
      for (int i = 0; i < n; ++i) {
        dx[i] = xm + 0.5 * hx * g.x[i] - c.cx;
        dy[i] = ym + 0.5 * hy * g.x[i] - c.cy;
      }
      gauss += P.tensor_sum(dx, dy, g.w.data(), n);
    }
  }
  return integral / (hx * hy) + 0.25 * gauss;
}

// Area-weighted mean over ra < r < rb, pa < phi < pb. A component centred at the origin contributes
// (pb - pa) int sigma r dr, integrated exactly in r (breakpoints and substitutions at its rims); an
// off-centre one (a clump) a tensor Gauss rule in (r, phi), subdivided to the profile's scale.
double ComposedDisk::sector_average(double ra, double rb, double pa, double pb) const {
  if (!(ra >= 0 && rb > ra && pb > pa)) throw std::invalid_argument("sector_average needs 0 <= ra < rb, pa < pb");
  double integral = 0;
  for (const Component& c : parts_) {
    const Profile& P = *c.profile;
    if (c.cx != 0 || c.cy != 0) {
      integral += offcentre_sector(c, ra, rb, pa, pb, 0);
      continue;
    }
    if (ra >= P.support || rb <= P.hole) continue;
    Singularities real, cplx;
    for (double r : P.rims) real.add(r, 0);  // sigma r is analytic in r at r = 0 for all profiles
    for (double r : P.rims) cplx.add(-r, 0);
    for (double r2 : P.singular_r2)
      if (r2 < 0) cplx.add(0, std::sqrt(-r2));
    auto f = [&](double r) { return P.sigma(r * r) * r; };
    auto skip = [&](double l, double r) { return l >= P.support || r <= P.hole; };
    integral += (pb - pa) * integral_with_breaks(f, ra, rb, real, cplx, 1.5 * P.scale, skip);
  }
  return integral / (0.5 * (pb - pa) * (rb - ra) * (rb + ra));
}

// Off-centre component over a sector: tensor Gauss–Legendre in (r, phi) on sigma r, the order from
// the distance to the component's singularities relative to the sector's size (bounded by the
// distance from the sector's middle to its corners); quartered where no order suffices. Exact for
// smooth components (the clumps); for an off-centre rim it converges only algebraically (no named
// disk has one).
double ComposedDisk::offcentre_sector(const Component& c, double ra, double rb, double pa, double pb,
                                      int depth) const {
  const Profile& P = *c.profile;
  const double rm = 0.5 * (ra + rb), pm = 0.5 * (pa + pb);
  const double mx = rm * std::cos(pm), my = rm * std::sin(pm);
  double bound = 0;
  for (double r : {ra, rb})
    for (double p : {pa, pb}) bound = std::max(bound, std::hypot(r * std::cos(p) - mx, r * std::sin(p) - my));
  const double dc = std::hypot(mx - c.cx, my - c.cy);
  const double rmin = std::max(0.0, dc - bound), rmax = dc + bound;
  if (rmin >= P.support || rmax <= P.hole) return 0;
  const double w = std::max(rb - ra, rb * (pb - pa));
  int n = gauss_order(singular_distance(P, rmin * rmin, rmax * rmax), w);
  if (n == 0 && depth < 12) {
    return offcentre_sector(c, ra, rm, pa, pm, depth + 1) + offcentre_sector(c, rm, rb, pa, pm, depth + 1) +
           offcentre_sector(c, ra, rm, pm, pb, depth + 1) + offcentre_sector(c, rm, rb, pm, pb, depth + 1);
  }
  if (n == 0) n = 16;
  const GaussRule& g = gauss_rule(n);
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    const double p = pm + 0.5 * (pb - pa) * g.x[j], cp = std::cos(p), sp = std::sin(p);
    double row = 0;
    for (int i = 0; i < n; ++i) {
      const double r = rm + 0.5 * (rb - ra) * g.x[i], dx = r * cp - c.cx, dy = r * sp - c.cy;
      row += g.w[i] * P.sigma(dx * dx + dy * dy) * r;
    }
    sum += g.w[j] * row;
  }
  return 0.25 * (rb - ra) * (pb - pa) * sum;
}

}  // namespace diskgrav::analytic
