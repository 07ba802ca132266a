// The `diskgrav stability warm-start` study (docs/stability.md): a changed density solved by SOR from
// the previous solution and from zero, against the Cartesian convolution's fixed cost.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diskgrav/study_cylinder.hpp"

namespace diskgrav {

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
  double error_l2 = 0;  // unweighted relative L2 of Phi over the square (reference.hpp's measure_errors)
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

// JSON: {"study", "grid", "config", "series" or "cases"}; the command adds "provenance".
nlohmann::json to_json(const WarmStartStudy& s);

}  // namespace diskgrav
