// The exact answer of an analytic disk on a solver's cells (potential, acceleration, density in both
// samplings) and the error measures against it: the references of the accuracy harness and the
// stability studies.
#pragma once
#include <limits>
#include <span>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/green_kernel.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

struct ErrorStats {
  double phi_l2 = 0;   // ||Phi - Phi_exact||_2 / ||Phi_exact||_2 over all cells
  double phi_max = 0;  // max |Phi - Phi_exact| / max |Phi_exact|
  // |g - g_exact| / |g_exact| over the cells inside the disk (sigma > 0 at the centre; for infinite
  // disks, also within half the extent of the origin, away from their truncation at the grid edge).
  double g_p50 = 0, g_p90 = 0, g_p99 = 0, g_max = 0;
  std::size_t force_cells = 0;
};

// The exact answer on a grid's cells, with the density in both samplings.
struct Reference {
  std::vector<double> phi;
  std::vector<Vec2> g;
  std::vector<char> in_disk;            // the cells the force statistics cover (ErrorStats)
  std::vector<double> sigma_point, sigma_average;
};

// For the `softened` kernel the reference is the disk seen at height eps, Phi(x, y, eps) (disks with
// phi3d only; g by a fourth-order difference of it); otherwise the in-plane Phi and g.
Reference reference_on(const AnalyticDisk& disk, const CartesianGrid& grid, double softening = 0);
// On a cylindrical plane grid: g as (g_r, g_phi), densities as sector averages (point values too);
// infinite disks are cut at r = extent (the Cartesian grid cuts them at its square).
Reference reference_on(const AnalyticDisk& disk, const CylindricalGrid& grid);

// The exact answer on a Cartesian grid for a point-sampled kernel: the Reference without the cell
// averages, which reference_on() would integrate adaptively for every cell (seconds per case for a
// turned disk, whose rim has no closed-form rectangle average); in_disk is sigma > 0.
Reference point_reference(const AnalyticDisk& disk, const CartesianGrid& grid);

// Whether the disk has the reference the kernel needs (an exact potential; for `softened`, off the plane).
bool has_reference(const AnalyticDisk& disk, KernelKind kernel);

ErrorStats measure_errors(std::span<const double> phi, std::span<const double> gx,
                          std::span<const double> gy, const Reference& ref);

// Relative difference of two in-plane fields on the cells of a cylindrical grid (layout a[k*nr + i]).
struct PlaneError {
  double l2 = 0;   // area-weighted: sqrt(sum A_c (a - b)^2 / sum A_c b^2), cells with r_i < r_limit
  double max = 0;  // max |a - b| / max |b| over the same cells
};
// Area weights make the L2 norm that of the plane, not of the index space: the cells near the axis
// are thin wedges and would otherwise count as much as the wide outer ones.
PlaneError plane_error(const CylindricalGrid& g, std::span<const double> a, std::span<const double> b,
                       double r_limit = std::numeric_limits<double>::infinity());
// The disk's exact in-plane potential at the cell centres: only the part of
// reference_on(disk, CylindricalGrid) the studies need, without its sector averages (seconds per grid).
std::vector<double> exact_on_plane(const AnalyticDisk& disk, const CylindricalGrid& g);

}  // namespace diskgrav
