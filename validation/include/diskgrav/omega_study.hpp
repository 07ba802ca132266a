// The `diskgrav stability omega` study (docs/stability.md): SOR sweeps to tolerance versus the
// over-relaxation factor omega, per harmonic of the cylindrical solver.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diskgrav/study_cylinder.hpp"

namespace diskgrav {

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

// JSON: {"study", "grid", "config", "series" or "cases"}; the command adds "provenance".
nlohmann::json to_json(const OmegaStudy& s);

}  // namespace diskgrav
