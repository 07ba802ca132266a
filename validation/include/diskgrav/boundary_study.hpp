// The `diskgrav stability boundary` study (docs/stability.md): the multipole boundary's error versus
// cylinder radius and expansion order, against a direct-sum boundary on the same grid.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diskgrav/fftw.hpp"
#include "diskgrav/reference.hpp"

namespace diskgrav {

struct BoundaryConfig {
  std::string disk = "clumps";  // non-axisymmetric, exact in-plane potential
  double disk_radius = 1;       // the clumps disk's rim; the cylinder radius is ratio x this
  int cells_per_radius = 32;    // hr = disk_radius / cells_per_radius, fixed over the radii
  int nphi = 128;
  std::vector<double> ratios{1.25, 1.5, 2, 2.5, 3};
  std::vector<int> orders{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  int threads = 1;
  Planner planner = Planner::measure;
  // The slope fit ignores boundary errors below this (round-off of the direct solves is ~1e-15).
  double fit_floor = 1e-12;
  // InputError for a ratio <= 1, an order outside 0 .. MultipoleExpansion::max_order, non-positive sizes.
  void validate() const;
};

struct BoundaryRow {
  int order = 0;
  PlaneError boundary;  // against the same grid with the direct-sum boundary (the infinite order), r < disk radius
  PlaneError error;     // against the exact potential, r < disk radius
  double error_l2_cylinder = 0;  // against the exact potential, area-weighted L2 over the whole cylinder
  // The expansion's own truncation error where it is applied: max |multipole - direct sum| over the
  // side and top faces / max |direct sum|.
  double value_error = 0;
};

struct BoundarySeries {
  double ratio = 0, radius = 0;  // cylinder radius / disk radius (as gridded: nr hr / disk radius)
  int nr = 0, nz = 0;
  double mass_radius = 0;  // farthest massive point from the centre of mass (MultipoleExpansion::mass_radius)
  PlaneError floor;        // the direct-sum boundary's solution against the exact potential, r < disk radius
  double floor_l2_cylinder = 0;
  // The direct-sum boundary values (cell masses at cell centres) against the exact potential on the
  // side face in the plane: how exact the "exact" boundary is.
  double boundary_value_error = 0;
  // Least-squares slope of log10(boundary.l2) versus order over orders >= 2 above fit_floor, and the
  // per-order factor 10^slope; the same for the face values (value_error). A term of degree l is
  // ~ (r_mass / R)^l on the faces, so the face values should fall by about disk_radius / radius per order
  // (mass_radius counts the Gaussian tails down to 1e-15 of the mass, an upper bound). Inside the disk a
  // face error of azimuthal order m decays further like (r / R)^m, so the interior error falls faster.
  double fit_slope = 0, fit_factor = 0, value_fit_slope = 0, value_fit_factor = 0;
  double expected_factor = 0, disk_factor = 0;  // mass_radius / radius, disk_radius / radius
  int fit_points = 0;
  std::vector<BoundaryRow> rows;
};

struct BoundaryStudy {
  BoundaryConfig config;
  double hr = 0;
  std::string disk_description;
  std::vector<BoundarySeries> series;
  double seconds = 0;
};

BoundaryStudy run_boundary_study(const BoundaryConfig& config,
                                 const std::function<void(const BoundarySeries&)>& progress = {});

// JSON: {"study", "grid", "config", "series" or "cases"}; the command adds "provenance".
nlohmann::json to_json(const BoundaryStudy& s);

}  // namespace diskgrav
