// The warm start of a cylindrical SOR solve (warm_start.hpp).
#include "diskgrav/warm_start.hpp"

namespace diskgrav {

void prime_warm_start(CylindricalSolver& solver, std::span<const double> before, std::span<const double> after) {
  SolveControl c = solver.control();
  c.method = SolveMethod::direct;
  c.start = StartMode::warm;
  c.budget = 0;
  solver.set_control(c);
  solver.load_grid(before);
  solver.solve();
  solver.load_grid(after);
}

const SolveReport& solve_sor_warm(CylindricalSolver& solver, double tol, long budget, long max_iter) {
  solver.set_control({SolveMethod::sor, StartMode::warm, tol, max_iter, budget});
  return solver.solve();
}

}  // namespace diskgrav
