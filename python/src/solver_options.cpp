// The Python classes' options turned into a library solver (solver_options.hpp) through the solver
// factory (docs/design.md "The solver factory"), as app/potential_command.cpp does.
#include "solver_options.hpp"

#include <string>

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

namespace {

// The grid of the named spacing from its own lengths: uniform from hr (the cylindrical solver's
// in-plane cells), log from r0 and the outer radius r1; a length of the other spacing is refused
// rather than ignored.
PolarGrid polar_grid(const PolarArgs& a) {
  const RadialSpacing spacing = parse_radial_spacing(a.spacing);
  auto refuse = [&](const std::optional<double>& v, const char* name) {
    if (v) throw InputError(std::string(name) + " is not an option of the " + a.spacing + " polar grid");
  };
  auto need = [&](const std::optional<double>& v, const char* name) {
    if (!v) throw InputError("the " + a.spacing + " polar grid needs " + name);
    return *v;
  };
  if (spacing == RadialSpacing::uniform) {
    refuse(a.r0, "r0");
    refuse(a.r1, "r1");
    return PolarGrid::uniform(CylindricalGrid{a.nr, a.nphi, need(a.hr, "hr")});
  }
  refuse(a.hr, "hr");
  const double r0 = need(a.r0, "r0"), r1 = need(a.r1, "r1");
  return PolarGrid::logarithmic(a.nr, a.nphi, r0, r1);
}

}  // namespace

std::unique_ptr<GravitySolver> build_polar(const PolarArgs& a) {
  PolarOptions o;
  o.kernel.kind = parse_polar_kernel(a.kernel);
  if (o.kernel.kind == PolarKernel::cell && a.softening)
    throw InputError("softening is not used by the cell kernel (the exact razor-thin cell integral): "
                     "use kernel 'plummer-rr' or 'plummer'");
  o.kernel.softening = a.softening.value_or(0.0);  // a softened kernel's validate() refuses 0
  o.inner = parse_inner_mass(a.inner);
  o.threads = a.threads;
  SolverConfig config = SolverConfig::of_grid(polar_grid(a), o);
  config.validate();  // the grid, threads and kernel before the planner's name, as the others
  SolverNames names;
  names.planner = a.planner;
  config.set_names(names);
  return make_solver(config);
}

}  // namespace diskgrav::python
