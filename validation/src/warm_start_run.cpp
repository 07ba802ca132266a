// The warm-start study's SOR runs from a warm or a cold start (warm_start_run.hpp).
#include "warm_start_run.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/reference.hpp"
#include "diskgrav/solver_factory.hpp"
#include "diskgrav/warm_start.hpp"

namespace diskgrav::study {

WarmStartRun::WarmStartRun(const WarmStartConfig& cfg, const CylindricalGrid& g, std::vector<double> before,
                           std::vector<double> after, std::vector<double> reference, double floor)
    : cfg_(cfg),
      solver_(make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(g, options(cfg)))),
      before_(std::move(before)),
      after_(std::move(after)),
      reference_(std::move(reference)),
      floor_(floor) {}

CylindricalOptions WarmStartRun::options(const WarmStartConfig& cfg) {
  CylindricalOptions o = cfg.cylinder.options();
  o.multipole_order = cfg.multipole_order;
  o.control.max_iter = cfg.max_iter;
  return o;
}

// Warm: the old density solved exactly (the converged state of the previous time step), then the new
// density loaded; cold: the state forgotten. Either way the next SOR solve starts "warm" from it.
void WarmStartRun::prime(StartMode start) {
  if (start == StartMode::warm) {
    prime_warm_start(solver_, before_, after_);
  } else {
    solver_.reset_solution();
    solver_.load_grid(after_);
  }
}

const SolveReport& WarmStartRun::sor(double tol, long budget) {
  return solve_sor_warm(solver_, tol, budget, cfg_.max_iter);
}

double WarmStartRun::error() const { return plane_error(solver_.grid(), solver_.phi(), reference_).l2; }

StartResult WarmStartRun::run(StartMode start, std::vector<double>& sweep_seconds) {
  StartResult r;
  r.start = std::string(start_mode_name(start));
  run_budgets(start, r);
  run_curve(start, r, sweep_seconds);
  run_ladder(start, r);
  prime(start);
  r.default_tol = tolerance_run(1e-8);
  return r;
}

void WarmStartRun::run_budgets(StartMode start, StartResult& r) {
  for (long b : cfg_.budgets) {
    prime(start);
    const SolveReport& rep = sor(1e-8, b);
    r.budgets.push_back({b, error(), rep.residual, rep.seconds});
  }
}

// Error after each further sweep: budget-1 solves in a row continue the same stationary iteration.
// The curve runs past the largest budget and stops a decade below the floor or at curve_sweeps.
void WarmStartRun::run_curve(StartMode start, StartResult& r, std::vector<double>& sweep_seconds) {
  prime(start);
  const long longest = *std::max_element(cfg_.budgets.begin(), cfg_.budgets.end());
  for (long n = 1; n <= cfg_.curve_sweeps; ++n) {
    sweep_seconds.push_back(sor(1e-8, 1).phase_seconds("harmonics"));
    r.curve.push_back(error());
    if (r.budget_to_floor < 0 && r.curve.back() <= floor_) r.budget_to_floor = n;
    if (n >= longest && r.curve.back() <= 0.1 * floor_) break;
  }
}

// The largest tolerance on the ladder (4 per decade) whose solve reaches the floor.
void WarmStartRun::run_ladder(StartMode start, StartResult& r) {
  const int steps = static_cast<int>(std::ceil(4 * std::log10(cfg_.max_tol / cfg_.min_tol) - 1e-9));
  for (int n = 0; n <= steps; ++n) {
    const double tol = cfg_.max_tol * std::pow(10.0, -0.25 * n);
    prime(start);
    try {
      r.to_floor = tolerance_run(tol);
    } catch (const SolveError&) {
      continue;  // past max_iter at this tolerance: try the next
    }
    if (r.to_floor.reached) break;
  }
}

ToleranceRun WarmStartRun::tolerance_run(double tol) {
  const SolveReport& rep = sor(tol, 0);
  ToleranceRun t;
  t.tol = tol;
  t.total_sweeps = rep.iterations;
  for (int m = 0; m < solver_.harmonic_count(); ++m)
    t.max_sweeps = std::max(t.max_sweeps, solver_.harmonic_status(m).iterations);
  t.m0_sweeps = solver_.harmonic_status(0).iterations;
  t.error = error();
  t.residual = rep.residual;
  t.seconds = rep.seconds;
  t.harmonic_seconds = rep.phase_seconds("harmonics");
  t.reached = t.error <= floor_;
  return t;
}

}  // namespace diskgrav::study
