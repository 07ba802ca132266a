// The Python classes' options turned into a library solver (solver_options.hpp), as
// app/potential_command.cpp's cartesian_backend() and cylindrical_backend() do.
#include "solver_options.hpp"

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav::python {

namespace {

void check_threads(int threads) {
  if (threads < 0) throw InputError("threads must be 0 (all cores) or positive");
}

}  // namespace

std::unique_ptr<GravitySolver> build_cartesian(const CartesianArgs& a) {
  check_threads(a.threads);
  const CartesianGrid grid{a.nx, a.ny, a.x0, a.y0, a.hx, a.hy};
  grid.validate();
  CartesianOptions o;
  o.kernel = parse_kernel(a.kernel, a.softening.value_or(0.0));
  o.accel = parse_accel(a.accel);
  o.planner = parse_planner(a.planner);
  o.threads = a.threads;
  o.precision = parse_precision(a.precision);
  return make_cartesian_solver(grid, o);
}

std::unique_ptr<GravitySolver> build_cylindrical(const CylindricalArgs& a) {
  check_threads(a.threads);
  const CylindricalGrid grid{a.nr, a.nphi, a.hr};
  grid.validate();
  CylindricalOptions o;
  o.nz = a.nz.value_or(0);
  o.zmax = a.zmax.value_or(0.0);
  o.multipole_order = a.multipole_order;
  o.omega = a.omega.value_or(0.0);
  o.softening = a.softening.value_or(0.0);
  o.threads = a.threads;
  o.planner = parse_planner(a.planner);
  o.control.method = parse_solve_method(a.method);
  o.control.start = StartMode::warm;  // warm starts across calls, as a time-stepping caller wants
  o.control.tol = a.tol;
  o.control.max_iter = a.max_iter;
  o.control.budget = a.budget.value_or(0);
  o.control.validate();
  if (a.omega && !(*a.omega > 0 && *a.omega < 2))
    throw InputError("omega " + std::to_string(*a.omega) + " is outside (0, 2), where SOR converges");
  return std::make_unique<CylindricalSolver>(grid, o);
}

}  // namespace diskgrav::python
