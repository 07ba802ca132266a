// The `diskgrav stability` studies of the cylindrical solver (issue 3, docs/stability.md): SOR sweeps
// to tolerance versus omega per harmonic; warm starts after small density changes against cold starts
// and the Cartesian convolution's fixed cost; the multipole boundary's error versus cylinder radius and
// expansion order. Library functions that return the data; `diskgrav stability` writes it as JSON and
// scripts/plot_stability.py draws it.
#pragma once
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/fftw.hpp"

namespace diskgrav {

// ---- Shared pieces ----

// The cylinder of the omega and warm-start studies: nr x nphi plane cells, hr = radius / nr, and the
// solver's default height (hz = hr, zmax = radius: docs/method.md §2.1, ours), so nz = nr rounded to even.
// The default radius 2 is twice the rim of the `clumps` disk, as in the paper.
struct StudyCylinder {
  int nr = 64, nphi = 128;
  double radius = 2;
  int threads = 1;  // one thread: timings per core (docs/cylindrical-solver.md: this VM's 2 vCPUs ~ 1 core)
  Planner planner = Planner::measure;

  CylindricalGrid grid() const { return {nr, nphi, radius / nr}; }
  CylindricalOptions options() const;  // planner and threads, everything else the solver's default
  // InputError for a non-positive or too small size, radius or thread count.
  void validate() const;
};

// Relative difference of two in-plane fields on the cells of a cylindrical grid (layout a[k*nr + i]).
struct PlaneError {
  double l2 = 0;   // area-weighted: sqrt(sum A_c (a - b)^2 / sum A_c b^2), cells with r_i < r_limit
  double max = 0;  // max |a - b| / max |b| over the same cells
};
// Area weights make the L2 norm that of the plane, not of the index space: the cells near the axis
// are thin wedges and would otherwise count as much as the wide outer ones.
PlaneError plane_error(const CylindricalGrid& g, std::span<const double> a, std::span<const double> b,
                       double r_limit = std::numeric_limits<double>::infinity());
// The disk's exact in-plane potential at the cell centres: only the part of accuracy.hpp's
// reference_on(disk, CylindricalGrid) the studies need, without its sector averages (seconds per grid).
std::vector<double> exact_on_plane(const AnalyticDisk& disk, const CylindricalGrid& g);

// The warm start of a time step whose density changed (docs/method.md §2.1): `before` solved exactly (the
// direct method: the converged solution of the previous step), then `after` loaded, so that the next
// solve with StartMode::warm starts from that solution. Shared by the warm-start study and the accuracy
// harness's warm rows.
void prime_warm_start(CylindricalSolver& solver, std::span<const double> before, std::span<const double> after);
// An SOR solve from the solver's current state (StartMode::warm): to `tol`, or exactly `budget` sweeps
// per harmonic when budget > 0 (then it never fails).
const SolveReport& solve_sor_warm(CylindricalSolver& solver, double tol, long budget, long max_iter);

// ---- omega: sweeps to tolerance versus the over-relaxation factor, per harmonic ----

struct OmegaConfig {
  StudyCylinder cylinder;
  std::string disk = "clumps";              // a fixed density with real content in every harmonic studied
  std::vector<int> harmonics{0, 1, 8, 64};  // 64 is the Nyquist harmonic of nphi = 128
  std::vector<double> omegas;               // the coarse scan; empty: default_omega_scan()
  // Refinement: steps of refine_step within refine_steps of the coarse optimum and of the default
  // (refine_step 0: none).
  double refine_step = 0.002;
  int refine_steps = 25;
  // Each count: sweeps until the harmonic's residual is tol times its cold-start residual (the same
  // reduction for every m, however little of the sources it carries).
  double tol = 1e-10;
  long max_iter = 6000;  // the cap: an omega that needs more sweeps counts as not converging
  // InputError for an omega outside (0, 2), a harmonic outside 0 .. nphi/2, non-positive tol or cap.
  void validate() const;
};
// 0.05, 0.10, .., 1.95, then 1.96 .. 1.99: fine enough to show the blow-up towards 2.
std::vector<double> default_omega_scan();

struct OmegaPoint {
  double omega = 0;
  long iterations = 0;  // sweeps from a cold start to the tolerance, or max_iter when not reached
  double residual = 0;  // the harmonic's share of the global relative residual at the end (as the solver reports)
  bool converged = false;
};

struct OmegaSeries {
  int m = 0;
  double initial_residual = 0;                  // the harmonic's share of the global relative residual at a cold start
  double jacobi_radius = 0, default_omega = 0;  // rho_J and the solver's optimal_omega(m)
  long default_iterations = 0;
  // The scan's optimal plateau: every scanned omega in [best_omega, best_omega_end] needs best_iterations.
  double best_omega = 0, best_omega_end = 0;
  long best_iterations = 0;
  double distance = 0;             // from the default to that plateau (0 inside it)
  std::vector<OmegaPoint> points;  // coarse and refined, sorted by omega
};

struct OmegaStudy {
  OmegaConfig config;
  CylinderDomain domain;
  std::string disk_description;
  std::vector<OmegaSeries> series;
  double seconds = 0;
};

OmegaStudy run_omega_study(const OmegaConfig& config, const std::function<void(const OmegaSeries&)>& progress = {});

// ---- warm-start: a changed density solved from the previous solution, from zero, and by the FFT ----

struct WarmStartConfig {
  StudyCylinder cylinder;
  int multipole_order = 2;              // the paper's MacCullagh boundary
  std::vector<long> budgets{1, 5, 15};  // fixed budgets (sweeps per harmonic), the paper's 1 .. 15 per step
  long curve_sweeps = 600;              // the error-versus-sweeps curves stop here at the latest
  // The tolerance ladder searched for the cheapest solve that reaches the discretisation error:
  // 4 steps per decade from max_tol down to min_tol.
  double max_tol = 1e-1, min_tol = 1e-12;
  long max_iter = 50000;
  int cartesian_repeats = 5;       // Cartesian solve time: the median of this many
  std::vector<std::string> cases;  // empty: warm_start_case_names()
  // InputError for a non-positive budget, curve, tolerance or repeat count, or an unknown case.
  void validate() const;
};
// rotate-cell (by one cell, 2 pi / nphi), rotate-0.01 (0.01 rad), grow-clump (one clump's amplitude
// +10 %), new-clumps (six clumps appear); each starts from the `clumps` disk (docs/stability.md).
std::vector<std::string> warm_start_case_names();

struct BudgetPoint {
  long budget = 0;      // sweeps per harmonic
  double error = 0;     // in-plane Phi against the converged answer, PlaneError::l2 over the cylinder
  double residual = 0;  // the solver's global relative residual
  double seconds = 0;   // the whole solve (report().seconds)
};

struct ToleranceRun {
  double tol = 0;
  long total_sweeps = 0, max_sweeps = 0, m0_sweeps = 0;  // over all harmonics; the largest; m = 0's
  double error = 0, residual = 0;
  double seconds = 0, harmonic_seconds = 0;  // the whole solve; its per-harmonic phase
  bool reached = false;                      // error <= the case's discretisation error
};

struct StartResult {
  std::string start;  // "warm" (from the converged solution of the old density) or "cold" (from zero)
  std::vector<BudgetPoint> budgets;
  std::vector<double> curve;  // error after 1, 2, .. sweeps per harmonic (fixed-budget mode)
  long budget_to_floor = -1;  // fewest sweeps per harmonic whose error is <= the floor (-1: beyond the curve)
  ToleranceRun to_floor;      // the largest tolerance on the ladder whose solve reaches the floor
  ToleranceRun default_tol;   // the solver's default tolerance, 1e-8
};

struct CartesianTiming {
  int n = 0;  // n x n cells, h = hr, the square [-radius, radius]^2 covering the cylinder
  double h = 0;
  double seconds = 0, seconds_min = 0, seconds_max = 0;  // solve (potential only): median, min, max
  double error_l2 = 0;  // unweighted relative L2 of Phi over the square (accuracy.hpp's measure_errors)
  std::string kernel;
};

struct WarmCase {
  std::string name, description;
  double change = 0;       // ||sigma_new - sigma_old|| / ||sigma_new||, area-weighted
  double stale_error = 0;  // the old converged potential against the new one: the error of not solving
  double floor = 0;        // the new direct solution against the exact potential (discretisation + boundary)
  double direct_seconds = 0;
  StartResult warm, cold;
  CartesianTiming cartesian;
};

struct WarmStartStudy {
  WarmStartConfig config;
  CylinderDomain domain;
  std::vector<WarmCase> cases;
  double sweep_seconds = 0;  // one sweep of every harmonic (median over the curves' one-sweep solves)
  double seconds = 0;
};

WarmStartStudy run_warm_start_study(const WarmStartConfig& config,
                                    const std::function<void(const WarmCase&)>& progress = {});

// ---- boundary: the multipole boundary's error versus cylinder radius and expansion order ----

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

// ---- JSON: {"study", "grid", "config", "series" or "cases"}; the command adds "provenance". ----
nlohmann::json to_json(const OmegaStudy& s);
nlohmann::json to_json(const WarmStartStudy& s);
nlohmann::json to_json(const BoundaryStudy& s);

}  // namespace diskgrav
