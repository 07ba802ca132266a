// One SOR solver of the warm-start study taken through a case's change from a chosen start (warm: the
// old density's converged solution; cold: zero), measured against the direct answer of the new density.
#pragma once
#include <vector>

#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/warm_start_study.hpp"

namespace diskgrav::study {

class WarmStartRun {
 public:
  // `before` and `after`: the sampled densities; `reference`: the direct solution of `after`; `floor`:
  // its error against the exact potential (what "reached" means).
  WarmStartRun(const WarmStartConfig& cfg, const CylindricalGrid& g, std::vector<double> before,
               std::vector<double> after, std::vector<double> reference, double floor);

  // The study's cylinder with the configured multipole order and sweep cap.
  static CylindricalOptions options(const WarmStartConfig& cfg);

  // Fixed budgets, the error-versus-sweeps curve (one-sweep harmonic times appended to sweep_seconds),
  // the tolerance that reaches the floor and the default tolerance, all from `start`.
  StartResult run(StartMode start, std::vector<double>& sweep_seconds);

 private:
  void prime(StartMode start);
  const SolveReport& sor(double tol, long budget);
  double error() const;
  void run_budgets(StartMode start, StartResult& r);
  void run_curve(StartMode start, StartResult& r, std::vector<double>& sweep_seconds);
  void run_ladder(StartMode start, StartResult& r);
  ToleranceRun tolerance_run(double tol);

  const WarmStartConfig& cfg_;
  CylindricalSolver solver_;
  std::vector<double> before_, after_, reference_;
  double floor_;
};

}  // namespace diskgrav::study
