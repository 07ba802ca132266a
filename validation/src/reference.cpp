// The exact references on the cells of Cartesian and cylindrical grids, and the error measures
// against them (reference.hpp).
#include "diskgrav/reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "diskgrav/cartesian_solver.hpp"

namespace diskgrav {

namespace {

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - (p > 0));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// -grad of f(x, y) by fourth-order central differences with step d.
template <class F>
Vec2 minus_gradient(F f, double x, double y, double d) {
  auto diff = [&](double ex, double ey) {
    return (-f(x + 2 * ex, y + 2 * ey) + 8 * f(x + ex, y + ey) - 8 * f(x - ex, y - ey) +
            f(x - 2 * ex, y - 2 * ey)) / (12 * d);
  };
  return {-diff(d, 0), -diff(0, d)};
}

// The cells the force statistics cover: inside the disk; infinite disks are cut at the grid edge, so
// their forces are judged within half the extent of the origin, away from that cut.
bool in_force_region(const AnalyticDisk& disk, double x, double y, double sigma) {
  const double inner = 0.5 * disk.extent();
  return sigma > 0 && (std::isfinite(disk.support_radius()) || x * x + y * y < inner * inner);
}

}  // namespace

bool has_reference(const AnalyticDisk& disk, KernelKind kernel) {
  if (!disk.has_potential()) return false;
  if (kernel != KernelKind::softened) return true;
  try {
    (void)disk.phi3d(0.1, 0.1, 0.1);
    return true;
  } catch (const std::logic_error&) {
    return false;
  }
}

namespace {
// A reference with room for `cells` cells.
Reference sized(std::size_t cells) {
  Reference ref;
  ref.phi.resize(cells);
  ref.g.resize(cells);
  ref.in_disk.resize(cells);
  ref.sigma_point.resize(cells);
  ref.sigma_average.resize(cells);
  return ref;
}
}  // namespace

Reference reference_on(const AnalyticDisk& disk, const CartesianGrid& g, double softening) {
  Reference ref = sized(g.cells());
  const double step = 1e-3 * std::max(softening, std::min(g.hx, g.hy));
#pragma omp parallel for schedule(dynamic, 8)
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      const double x = g.xc(i), y = g.yc(j);
      if (softening > 0) {
        auto at_height = [&](double px, double py) { return disk.phi3d(px, py, softening); };
        ref.phi[c] = at_height(x, y);
        ref.g[c] = minus_gradient(at_height, x, y, step);
      } else {
        ref.phi[c] = disk.phi(x, y);
        ref.g[c] = disk.accel(x, y);
      }
      ref.sigma_point[c] = cartesian_cell_sample(disk, g, Sampling::point, i, j);
      ref.in_disk[c] = in_force_region(disk, x, y, ref.sigma_point[c]);
      ref.sigma_average[c] = cartesian_cell_sample(disk, g, Sampling::cell_average, i, j);
    }
  return ref;
}

Reference reference_on(const AnalyticDisk& disk, const CylindricalGrid& g) {
  Reference ref = sized(g.cells());
  const double cut_radius = std::isfinite(disk.support_radius()) ? std::numeric_limits<double>::infinity()
                                                                  : disk.extent();
#pragma omp parallel for schedule(dynamic, 4)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const std::size_t c = static_cast<std::size_t>(k) * g.nr + i;
      const double r = g.rc(i), p = g.phic(k), cp = std::cos(p), sp = std::sin(p);
      const double x = r * cp, y = r * sp;
      ref.phi[c] = disk.phi(x, y);
      const Vec2 gxy = disk.accel(x, y);
      ref.g[c] = {gxy.x * cp + gxy.y * sp, -gxy.x * sp + gxy.y * cp};
      ref.sigma_point[c] = disk.sigma(x, y);
      ref.in_disk[c] = in_force_region(disk, x, y, ref.sigma_point[c]);
      // Infinite disks are cut at the extent, as the Cartesian grid cuts them at its square; the
      // cylinder's outer half stays empty, as its multipole boundary requires.
      const bool cut = (i + 1) * g.hr > cut_radius * (1 + 1e-12);
      ref.sigma_average[c] = cut ? 0.0 : disk.sector_average(i * g.hr, (i + 1) * g.hr, k * g.hphi(), (k + 1) * g.hphi());
      if (cut) ref.sigma_point[c] = 0.0;
    }
  return ref;
}

Reference point_reference(const AnalyticDisk& disk, const CartesianGrid& g) {
  Reference ref;
  ref.phi.resize(g.cells());
  ref.g.resize(g.cells());
  ref.in_disk.resize(g.cells());
  ref.sigma_point.resize(g.cells());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      ref.phi[c] = disk.phi(g.xc(i), g.yc(j));
      ref.g[c] = disk.accel(g.xc(i), g.yc(j));
      ref.sigma_point[c] = disk.sigma(g.xc(i), g.yc(j));
      ref.in_disk[c] = ref.sigma_point[c] > 0;
    }
  return ref;
}

ErrorStats measure_errors(std::span<const double> phi, std::span<const double> gx,
                          std::span<const double> gy, const Reference& ref) {
  ErrorStats e;
  double num = 0, den = 0, dmax = 0, pmax = 0;
  std::vector<double> force;
  force.reserve(phi.size());
  for (std::size_t c = 0; c < phi.size(); ++c) {
    const double d = phi[c] - ref.phi[c];
    num += d * d;
    den += ref.phi[c] * ref.phi[c];
    dmax = std::max(dmax, std::abs(d));
    pmax = std::max(pmax, std::abs(ref.phi[c]));
    const double gmag = std::hypot(ref.g[c].x, ref.g[c].y);
    if (ref.in_disk[c] && gmag > 0)
      force.push_back(std::hypot(gx[c] - ref.g[c].x, gy[c] - ref.g[c].y) / gmag);
  }
  e.phi_l2 = std::sqrt(num / den);
  e.phi_max = dmax / pmax;
  e.force_cells = force.size();
  e.g_max = force.empty() ? 0 : *std::max_element(force.begin(), force.end());
  e.g_p50 = percentile(force, 0.50);
  e.g_p90 = percentile(force, 0.90);
  e.g_p99 = percentile(force, 0.99);
  return e;
}

PlaneError plane_error(const CylindricalGrid& g, std::span<const double> a, std::span<const double> b, double r_limit) {
  if (a.size() != g.cells() || b.size() != g.cells()) throw std::invalid_argument("plane_error: wrong field length");
  double e2 = 0, v2 = 0, emax = 0, vmax = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr && g.rc(i) < r_limit; ++i) {
      const std::size_t c = static_cast<std::size_t>(k) * g.nr + i;
      const double d = a[c] - b[c];
      e2 += g.cell_area(i) * d * d;
      v2 += g.cell_area(i) * b[c] * b[c];
      emax = std::max(emax, std::abs(d));
      vmax = std::max(vmax, std::abs(b[c]));
    }
  return {std::sqrt(e2 / v2), emax / vmax};
}

std::vector<double> exact_on_plane(const AnalyticDisk& disk, const CylindricalGrid& g) {
  std::vector<double> phi(g.cells());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      phi[static_cast<std::size_t>(k) * g.nr + i] =
          disk.phi(g.rc(i) * std::cos(g.phic(k)), g.rc(i) * std::sin(g.phic(k)));
  return phi;
}

}  // namespace diskgrav
