// Multipole expansion of a thin disk's mass about its centre of mass (or the axis) and its values on the cylinder's
// side and top faces (docs/method.md §2.1: MacCullagh's formula at order 2).
#include "diskgrav/multipole_boundary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace {

constexpr int table_size = MultipoleExpansion::max_order + 1;

// Cells holding less than this fraction of the mass are left out of the validity check: their whole
// potential lies below round-off, so whether the series converges for them does not matter (the
// tails of a Gaussian clump are positive in every ring).
constexpr double negligible_mass = 1e-15;

// q[l*(L+1) + m] = P_l^m(x) / sin(theta)^m for 0 <= m <= l <= L, x = cos(theta), without the
// Condon-Shortley phase (it cancels in the product P_l^m(x) P_l^m(0)). Dividing out sin^m keeps the
// recurrence finite on the axis; the caller multiplies by ((dx + i dy) / rho)^m = sin^m e^{i m phi}.
//   Q_m^m = (2m - 1)!!,  Q_{m+1}^m = x (2m + 1) Q_m^m,
//   Q_l^m = (x (2l - 1) Q_{l-1}^m - (l + m - 1) Q_{l-2}^m) / (l - m).
void legendre_over_sin(int L, double x, double* q) {
  double qmm = 1;
  for (int m = 0; m <= L; ++m) {
    if (m > 0) qmm *= 2 * m - 1;
    q[m * (L + 1) + m] = qmm;
    if (m + 1 <= L) q[(m + 1) * (L + 1) + m] = x * (2 * m + 1) * qmm;
    for (int l = m + 2; l <= L; ++l)
      q[l * (L + 1) + m] =
          (x * (2 * l - 1) * q[(l - 1) * (L + 1) + m] - (l + m - 1) * q[(l - 2) * (L + 1) + m]) / (l - m);
  }
}

}  // namespace

MultipoleExpansion::MultipoleExpansion(int order) : order_(order) {
  if (order < 0 || order > max_order)
    throw InputError("multipole order " + std::to_string(order) + " is outside 0 .. " + std::to_string(max_order));
  const std::size_t n = static_cast<std::size_t>(order + 1) * (order + 1);
  coeff_.assign(n, 0.0);
  re_.assign(n, 0.0);
  im_.assign(n, 0.0);
  std::array<double, table_size * table_size> q{};
  legendre_over_sin(order, 0.0, q.data());
  for (int l = 0; l <= order; ++l)
    for (int m = (l % 2); m <= l; m += 2) {  // l + m even: the rest vanish in the plane
      double ratio = 1;                      // (l - m)! / (l + m)!
      for (int f = l - m + 1; f <= l + m; ++f) ratio /= f;
      coeff_[index(l, m)] = (m == 0 ? 1.0 : 2.0) * ratio * q[index(l, m)];
    }
}

void MultipoleExpansion::compute(const CylindricalGrid& g, std::span<const double> sigma) {
  accumulate(g, sigma, centre_of_mass(g, sigma));
}

void MultipoleExpansion::compute(const CylinderDomain& d, std::span<const double> sigma) {
  compute(d.plane, sigma);
  // A disk that has drifted off the axis (the SPH code has no indirect term, so its momentum is not
  // conserved) can bring the sphere about its centre of mass, which holds all the mass, out to the
  // side face while all the mass is still inside R: then expand about the axis, where that sphere
  // stays inside as long as the outermost ring is empty. The dipole no longer vanishes there and the
  // order-L series keeps it.
  if (mass_ > 0 && !(nearest_boundary_point(d, centre_) > mass_radius_) && (centre_.x != 0 || centre_.y != 0))
    accumulate(d.plane, sigma, Vec2{});
}

Vec2 MultipoleExpansion::centre_of_mass(const CylindricalGrid& g, std::span<const double> sigma) {
  const int nr = g.nr, nphi = g.nphi;
  double mass = 0, mx = 0, my = 0;
  for (int k = 0; k < nphi; ++k) {
    const double c = std::cos(g.phic(k)), s = std::sin(g.phic(k));
    for (int i = 0; i < nr; ++i) {
      const double q = sigma[static_cast<std::size_t>(k) * nr + i] * g.cell_area(i);
      mass += q;
      mx += q * g.rc(i) * c;
      my += q * g.rc(i) * s;
    }
  }
  mass_ = mass;
  return mass > 0 ? Vec2{mx / mass, my / mass} : Vec2{};
}

double MultipoleExpansion::nearest_boundary_point(const CylinderDomain& d, Vec2 c) {
  // Exact over the points fill_boundary visits, in O(nphi): on each side column the lowest point
  // (z_0) is the nearest; on each top ray the distance is convex in r, smallest at the point r_i
  // nearest to the foot of c on the ray (its neighbours checked against rounding).
  const CylindricalGrid& g = d.plane;
  double nearest = INFINITY;
  for (int k = 0; k < g.nphi; ++k) {
    const double cs = std::cos(g.phic(k)), sn = std::sin(g.phic(k));
    nearest = std::min(nearest, std::hypot(g.radius() * cs - c.x, g.radius() * sn - c.y, d.zc(0)));
    const int foot = std::clamp(static_cast<int>(std::floor((c.x * cs + c.y * sn) / g.hr)), 0, g.nr - 1);
    for (int i = std::max(0, foot - 1); i <= std::min(g.nr - 1, foot + 1); ++i)
      nearest = std::min(nearest, std::hypot(g.rc(i) * cs - c.x, g.rc(i) * sn - c.y, d.zmax()));
  }
  return nearest;
}

void MultipoleExpansion::accumulate(const CylindricalGrid& g, std::span<const double> sigma, Vec2 centre) {
  const int nr = g.nr, nphi = g.nphi;
  const double mass = mass_;
  centre_ = centre;
  std::fill(re_.begin(), re_.end(), 0.0);
  std::fill(im_.begin(), im_.end(), 0.0);
  mass_radius_ = 0;
  outer_ring_mass_ = false;
  const double cr = std::hypot(centre_.x, centre_.y), cphi = std::atan2(centre_.y, centre_.x);
  for (int k = 0; k < nphi; ++k) {
    const double c = std::cos(g.phic(k)), s = std::sin(g.phic(k));
    int imin = nr, imax = -1;
    for (int i = 0; i < nr; ++i) {
      const double q = sigma[static_cast<std::size_t>(k) * nr + i] * g.cell_area(i);
      if (!(q > 0)) continue;
      if (q > negligible_mass * mass) {
        imin = std::min(imin, i);
        imax = i;
      }
      // B_lm += q |w|^(l-m) w^m, w the cell centre about the expansion centre (l - m even).
      const double wx = g.rc(i) * c - centre_.x, wy = g.rc(i) * s - centre_.y, w2 = wx * wx + wy * wy;
      double pr = q, pi = 0;  // q w^m
      for (int m = 0; m <= order_; ++m) {
        double ar = pr, ai = pi;  // q |w|^(l-m) w^m, starting at l = m
        for (int l = m; l <= order_; l += 2) {
          re_[index(l, m)] += ar;
          im_[index(l, m)] += ai;
          ar *= w2;
          ai *= w2;
        }
        const double t = pr * wx - pi * wy;
        pi = pr * wy + pi * wx;
        pr = t;
      }
    }
    if (imax < 0) continue;
    outer_ring_mass_ = outer_ring_mass_ || imax == nr - 1;
    // Farthest point of the sector column's massive part [imin hr, (imax + 1) hr] x [phi_k +- hphi/2]
    // from the expansion centre c: |p - c|^2 = r^2 + cr^2 - 2 r cr cos(phi - cphi) is convex in r, so its
    // maximum sits at an end of the radial range and at the angle nearest to cphi + pi.
    const double pa = g.phic(k) - 0.5 * g.hphi(), pb = g.phic(k) + 0.5 * g.hphi();
    const double opposite = std::remainder(cphi + std::numbers::pi - g.phic(k), 2 * std::numbers::pi);
    const double cos_min =
        std::abs(opposite) <= 0.5 * g.hphi() ? -1.0 : std::min(std::cos(pa - cphi), std::cos(pb - cphi));
    for (const double r : {imin * g.hr, (imax + 1) * g.hr})
      mass_radius_ = std::max(mass_radius_, std::sqrt(std::max(0.0, r * r + cr * cr - 2 * r * cr * cos_min)));
  }
}

double MultipoleExpansion::potential(double x, double y, double z) const {
  const double dx = x - centre_.x, dy = y - centre_.y;
  const double rho = std::sqrt(dx * dx + dy * dy + z * z);
  std::array<double, table_size * table_size> q;
  legendre_over_sin(order_, z / rho, q.data());
  const double ux = dx / rho, uy = dy / rho;  // sin(theta) e^{i phi}
  double sum = 0;
  double pr = 1, pi = 0;  // u^m
  for (int m = 0; m <= order_; ++m) {
    double inv = 1;  // rho^-(l+1), starting at l = 0
    for (int l = 0; l <= order_; ++l) {
      inv /= rho;
      if (l < m || (l + m) % 2 != 0) continue;
      const std::size_t n = index(l, m);
      // Re[u^m conj(B_lm)]
      sum += coeff_[n] * q[n] * inv * (pr * re_[n] + pi * im_[n]);
    }
    const double t = pr * ux - pi * uy;
    pi = pr * uy + pi * ux;
    pr = t;
  }
  return -sum;
}

void MultipoleExpansion::evaluate_boundary(const CylinderDomain& d, std::span<double> side,
                                           std::span<double> top) const {
  if (outer_ring_mass_)
    throw SolveError("the density reaches the outermost ring (r > " + std::to_string((d.plane.nr - 1) * d.plane.hr) +
                     "): the multipole boundary needs the outer ring empty; enlarge the cylinder");
  fill_boundary(
      d, [&](double r, double phi, double z) { return potential(r * std::cos(phi), r * std::sin(phi), z); }, side,
      top);
  const double nearest = nearest_boundary_point(d, centre_);
  if (mass_ > 0 && !(nearest > mass_radius_))
    throw SolveError("the multipole boundary is invalid: mass reaches " + std::to_string(mass_radius_) +
                     " from the expansion centre, a boundary point lies at " + std::to_string(nearest));
}

}  // namespace diskgrav
