// The warm start of a cylindrical SOR solve from the converged solution of the previous density
// (docs/method.md §2.1), shared by the warm-start study and the accuracy harness's warm rows.
#pragma once
#include <span>

#include "diskgrav/cylindrical_solver.hpp"

namespace diskgrav {

// The warm start of a time step whose density changed (docs/method.md §2.1): `before` solved exactly (the
// direct method: the converged solution of the previous step), then `after` loaded, so that the next
// solve with StartMode::warm starts from that solution.
void prime_warm_start(CylindricalSolver& solver, std::span<const double> before, std::span<const double> after);
// An SOR solve from the solver's current state (StartMode::warm): to `tol`, or exactly `budget` sweeps
// per harmonic when budget > 0 (then it never fails).
const SolveReport& solve_sor_warm(CylindricalSolver& solver, double tol, long budget, long max_iter);

}  // namespace diskgrav
