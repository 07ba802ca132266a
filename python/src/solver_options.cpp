// The Python classes' options turned into a library solver (solver_options.hpp) through the solver
// factory (docs/design.md "The solver factory"), as app/potential_command.cpp does.
#include "solver_options.hpp"

#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"

namespace diskgrav::python {

std::unique_ptr<GravitySolver> build_cartesian(const CartesianArgs& a) {
  CartesianOptions o;
  o.kernel.softening = a.softening.value_or(0.0);
  o.threads = a.threads;
  SolverConfig config = SolverConfig::of_grid(CartesianGrid{a.nx, a.ny, a.x0, a.y0, a.hx, a.hy}, o);
  config.validate();  // the grid and threads before the names, as the program
  SolverNames names;
  names.kernel = a.kernel;
  names.accel = a.accel;
  names.precision = a.precision;
  names.planner = a.planner;
  config.set_names(names);
  return make_solver(config);
}

std::unique_ptr<GravitySolver> build_cylindrical(const CylindricalArgs& a) {
  // None is each harmonic's optimum; a value given must lie in (0, 2) (the factory's check).
  CylindricalOptions o;
  o.nz = a.nz.value_or(0);
  o.zmax = a.zmax.value_or(0.0);
  o.multipole_order = a.multipole_order;
  o.omega = a.omega;
  o.softening = a.softening.value_or(0.0);
  o.threads = a.threads;
  o.control.start = StartMode::warm;  // warm starts across calls, as a time-stepping caller wants
  o.control.tol = a.tol;
  o.control.max_iter = a.max_iter;
  o.control.budget = a.budget.value_or(0);
  SolverConfig config = SolverConfig::of_grid(CylindricalGrid{a.nr, a.nphi, a.hr}, o);
  SolverNames names;
  names.planner = a.planner;
  names.method = a.method;
  config.set_names(names);
  return make_solver(config);
}

}  // namespace diskgrav::python
