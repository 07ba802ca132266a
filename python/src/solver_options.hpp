// The Python classes' options turned into a library solver, with the program's option names, defaults
// and checks (app/potential_command.cpp; the polar solver's names from docs/polar-solver.md): each
// builder fills a SolverConfig and calls make_solver (docs/design.md "The solver factory"); no
// concrete solver class is named here.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "diskgrav/gravity_solver.hpp"

namespace diskgrav::python {

struct CartesianArgs {
  int nx = 0, ny = 0;
  double hx = 0, hy = 0, x0 = 0, y0 = 0;
  std::string kernel = "lattice", precision = "double", accel = "fd", planner = "measure";
  int threads = 1;  // 0: all cores
  std::optional<double> softening;
};

struct CylindricalArgs {
  int nr = 0, nphi = 0;
  double hr = 0;
  std::optional<int> nz;
  std::optional<double> zmax, omega, softening;
  std::string method = "direct", planner = "measure";
  int multipole_order = 2;
  double tol = 1e-8;
  long max_iter = 20000;
  std::optional<long> budget;
  int threads = 1;
};

struct PolarArgs {
  int nr = 0, nphi = 0;
  std::optional<double> hr, r0, r1, softening;  // hr: uniform grid; r0, r1: log grid
  std::string spacing = "uniform", kernel = "cell", inner = "excluded", planner = "measure";
  int threads = 1;
};

// Throw InputError (ValueError in Python) with the program's message for a bad option.
std::unique_ptr<GravitySolver> build_cartesian(const CartesianArgs& args);
std::unique_ptr<GravitySolver> build_cylindrical(const CylindricalArgs& args);
// Also refuses a length of the other spacing's grid, a softening the cell kernel would ignore.
std::unique_ptr<GravitySolver> build_polar(const PolarArgs& args);

}  // namespace diskgrav::python
