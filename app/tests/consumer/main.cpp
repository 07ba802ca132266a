// A user's program: the potential of one cell of unit density at its own centre with the paper kernel
// is -sigma hx hy K(0,0) = -(h^2)(2/h) = -2h; exits 0 when the installed library agrees.
#include <cmath>
#include <cstdio>
#include <vector>

#include "diskgrav/cartesian_solver.hpp"

int main() {
  const auto grid = diskgrav::CartesianGrid::square(8, 1.0);
  diskgrav::CartesianOptions o;
  o.kernel = {diskgrav::KernelKind::paper};
  o.planner = diskgrav::Planner::estimate;
  diskgrav::CartesianSolver solver(grid, o);
  std::vector<double> sigma(grid.cells(), 0.0);
  sigma[3 * 8 + 4] = 1.0;
  solver.load_grid(sigma);
  solver.solve();
  const double got = solver.phi()[3 * 8 + 4], want = -2 * grid.hx;
  std::printf("phi = %.15g, expected %.15g\n", got, want);
  return std::abs(got - want) < 1e-12 ? 0 : 1;
}
