// The solver factory (docs/design.md "The solver factory"): one SolverConfig names a backend, its grid
// and its typed options; make_solver() builds it behind the GravitySolver interface, and
// make_concrete_solver<T>() as its concrete type for timed loops without a virtual call. The grid is
// derived from the caller's lengths here and only here (named constructors), so a solver's domain and
// the config's kept_radius() / cell_size() agree by construction. Option names given as strings (CLI
// flags, scene keys, Python keywords) are turned into the options' enums here only (the parse_*
// functions, SolverConfig::set_names), once, while reading; SolverConfig holds no strings.
#pragma once
#include <memory>
#include <string>
#include <string_view>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/polar_solver.hpp"

namespace diskgrav {

enum class SolverKind { cartesian, cylindrical, polar };
SolverKind parse_solver_kind(std::string_view name);  // "cartesian", "cylindrical", "polar"; InputError otherwise
std::string_view solver_kind_name(SolverKind kind);

// The options' names (the inverses are the *_name functions beside each enum); each throws InputError
// naming the known values.
// "paper", "cell-average", "integrated", "lattice", "softened"; `softened` needs a positive softening.
KernelSpec parse_kernel(std::string_view name, double softening = 0);
AccelMethod parse_accel(std::string_view name);  // "fd", "kernel"
Precision parse_precision(std::string_view name);  // "double", "single"
Planner parse_planner(std::string_view name);  // "estimate", "measure", "patient", "exhaustive", "wisdom-only"
SolveMethod parse_solve_method(std::string_view name);  // "sor", "direct"
StartMode parse_start_mode(std::string_view name);  // "warm", "cold", "boundary"

// The options a user names (CLI flags, scene keys), as given.
struct SolverNames {
  std::string kernel = "lattice", accel = "fd", precision = "double", planner = "measure", method = "sor";
};

struct SolverConfig {
  // The largest ratio of a Cartesian cell's sides, max(hx, hy) / min(hx, hy), validate() accepts.
  static constexpr double max_cell_aspect = 1000;

  SolverKind kind = SolverKind::cartesian;
  // Only the grid and options of `kind` are used.
  CartesianGrid cartesian_grid;
  CartesianOptions cartesian;
  CylindricalGrid cylindrical_grid;
  CylindricalOptions cylindrical;
  PolarGrid polar_grid;
  PolarOptions polar;

  // The square [-half_width, half_width]^2 in cells of side `cell`, which must divide 2 half_width
  // into an even number of cells (the origin on a cell corner); InputError otherwise.
  static SolverConfig square(double half_width, double cell, const CartesianOptions& options = {});
  // A Cartesian grid given cell by cell (a density file's).
  static SolverConfig of_grid(const CartesianGrid& grid, const CartesianOptions& options = {});
  // The cylinder of nr = round(radius / hr) rings of width hr (the rounding every caller sees: the
  // grid's radius is nr hr) and nphi cells around.
  static SolverConfig cylinder(double radius, double hr, int nphi, const CylindricalOptions& options = {});
  static SolverConfig of_grid(const CylindricalGrid& grid, const CylindricalOptions& options = {});
  // The polar convolution solver (docs/polar-solver.md) on a uniform grid (a cylindrical grid's
  // in-plane cells: PolarGrid::uniform) or a log-polar one.
  static SolverConfig of_grid(const PolarGrid& grid, const PolarOptions& options = {});

  // Parses the names that `kind` uses into its options (Cartesian: kernel, with the softening already
  // in cartesian.kernel.softening, accel, precision, planner; cylindrical: planner, method); the
  // other backend's names are not looked at; polar: planner). InputError naming the known values.
  void set_names(const SolverNames& names);

  // Throws InputError with one message per bad field: the grid (Cartesian cells at most max_cell_aspect
  // from square), threads, and for the cylinder the
  // vertical domain, the solve control (a tolerance in (0, 1), max_iter and budget at most
  // SolveControl::max_sweeps) and omega (given: in (0, 2)). The solvers' constructors check the rest (memory).
  void validate() const;
  // The solver's kept_radius() and its nominal cell size (Cartesian max(hx, hy), cylindrical and
  // uniform polar hr, log polar the outer ring's width),
  // without building it.
  double kept_radius() const;
  double cell_size() const;
  // Bytes the solver will hold (the memory checks before building it).
  std::size_t memory_bytes() const;
};

// The configured solver behind the common interface (Cartesian of options.precision). Validates first.
std::unique_ptr<GravitySolver> make_solver(const SolverConfig& config);

// The configured solver as its concrete type T (BasicCartesianSolver<double | float>, CylindricalSolver
// or PolarSolver), for benchmark loops with no virtual call. Throws InputError when T is not the
// config's kind and precision.
template <class T>
T make_concrete_solver(const SolverConfig& config);

namespace detail {
void require_kind(const SolverConfig& config, SolverKind kind, Precision precision, std::string_view type);
}

template <class T>
T make_concrete_solver(const SolverConfig& config) {
  config.validate();
  if constexpr (std::is_same_v<T, CylindricalSolver>) {
    detail::require_kind(config, SolverKind::cylindrical, Precision::double_precision, "CylindricalSolver");
    return T(config.cylindrical_grid, config.cylindrical);
  } else if constexpr (std::is_same_v<T, PolarSolver>) {
    detail::require_kind(config, SolverKind::polar, Precision::double_precision, "PolarSolver");
    return T(config.polar_grid, config.polar);
  } else {
    detail::require_kind(config, SolverKind::cartesian, T::precision, "BasicCartesianSolver");
    return T(config.cartesian_grid, config.cartesian);
  }
}

}  // namespace diskgrav
