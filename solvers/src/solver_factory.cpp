// The solver factory: the option names parsed into enums (the only place a name is parsed), SolverConfig's
// named constructors (the grid from the caller's lengths), its checks, and make_solver.
#include "diskgrav/solver_factory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

SolverKind parse_solver_kind(std::string_view name) {
  if (name == "cartesian") return SolverKind::cartesian;
  if (name == "cylindrical") return SolverKind::cylindrical;
  if (name == "polar") return SolverKind::polar;
  throw InputError(fmt::format("unknown solver '{}' (known: cartesian, cylindrical, polar)", name));
}

std::string_view solver_kind_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::cartesian: return "cartesian";
    case SolverKind::cylindrical: return "cylindrical";
    case SolverKind::polar: return "polar";
  }
  return "?";
}

KernelSpec parse_kernel(std::string_view name, double softening) {
  for (KernelKind k : kernel_kinds()) {
    if (kernel_name(k) != name) continue;
    if (k == KernelKind::softened && !(softening > 0 && std::isfinite(softening)))
      throw InputError("kernel 'softened' needs a positive --softening length");
    return {k, k == KernelKind::softened ? softening : 0.0};
  }
  std::string known;
  for (const auto& n : kernel_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown kernel '" + std::string(name) + "' (known: " + known + ")");
}

AccelMethod parse_accel(std::string_view name) {
  if (name == "fd") return AccelMethod::finite_difference;
  if (name == "kernel") return AccelMethod::kernel;
  throw InputError("unknown acceleration method '" + std::string(name) + "' (known: fd, kernel)");
}

Precision parse_precision(std::string_view name) {
  if (name == "double") return Precision::double_precision;
  if (name == "single") return Precision::single_precision;
  throw InputError("unknown precision '" + std::string(name) + "' (known: double, single)");
}

Planner parse_planner(std::string_view name) {
  for (Planner p : {Planner::estimate, Planner::measure, Planner::patient, Planner::exhaustive,
                    Planner::wisdom_only})
    if (planner_name(p) == name) return p;
  throw InputError("unknown FFTW planner '" + std::string(name) +
                   "' (known: estimate, measure, patient, exhaustive, wisdom-only)");
}

SolveMethod parse_solve_method(std::string_view name) {
  if (name == "sor") return SolveMethod::sor;
  if (name == "direct") return SolveMethod::direct;
  throw InputError("unknown method '" + std::string(name) + "' (known: sor, direct)");
}

StartMode parse_start_mode(std::string_view name) {
  for (StartMode s : {StartMode::warm, StartMode::cold, StartMode::boundary})
    if (start_mode_name(s) == name) return s;
  throw InputError("unknown start '" + std::string(name) + "' (known: warm, cold, boundary)");
}

SolverConfig SolverConfig::square(double half_width, double cell, const CartesianOptions& options) {
  const long n = std::lround(2 * half_width / cell);
  if (std::abs(n * cell - 2 * half_width) > 1e-9 * half_width || n % 2 != 0)
    throw InputError(fmt::format("cell = {} must divide 2 half_width = {} into an even number of cells "
                                 "(origin on a cell corner)", cell, 2 * half_width));
  return of_grid(CartesianGrid::square(static_cast<int>(n), half_width), options);
}

SolverConfig SolverConfig::of_grid(const CartesianGrid& grid, const CartesianOptions& options) {
  SolverConfig c;
  c.kind = SolverKind::cartesian;
  c.cartesian_grid = grid;
  c.cartesian = options;
  return c;
}

SolverConfig SolverConfig::cylinder(double radius, double hr, int nphi, const CylindricalOptions& options) {
  return of_grid(CylindricalGrid{static_cast<int>(std::lround(radius / hr)), nphi, hr}, options);
}

SolverConfig SolverConfig::of_grid(const CylindricalGrid& grid, const CylindricalOptions& options) {
  SolverConfig c;
  c.kind = SolverKind::cylindrical;
  c.cylindrical_grid = grid;
  c.cylindrical = options;
  return c;
}

SolverConfig SolverConfig::of_grid(const PolarGrid& grid, const PolarOptions& options) {
  SolverConfig c;
  c.kind = SolverKind::polar;
  c.polar_grid = grid;
  c.polar = options;
  return c;
}

void SolverConfig::set_names(const SolverNames& names) {
  if (kind == SolverKind::polar) {
    polar.planner = parse_planner(names.planner);
  } else if (kind == SolverKind::cartesian) {
    cartesian.kernel = parse_kernel(names.kernel, cartesian.kernel.softening);
    cartesian.accel = parse_accel(names.accel);
    cartesian.planner = parse_planner(names.planner);
    cartesian.precision = parse_precision(names.precision);
  } else {
    cylindrical.planner = parse_planner(names.planner);
    cylindrical.control.method = parse_solve_method(names.method);
  }
}

void SolverConfig::validate() const {
  if (kind == SolverKind::polar) {
    polar_grid.validate();
    if (polar.threads < 0) throw InputError("threads must be 0 (all cores) or positive");
    polar.kernel.validate();
    return;
  }
  if (kind == SolverKind::cartesian) {
    cartesian_grid.validate();
    if (cartesian.threads < 0) throw InputError("threads must be 0 (all cores) or positive");
    // Cells far from square are no disk grid (and the lattice kernel's Bessel sum overflows past
    // about 1e7).
    const double aspect = std::max(cartesian_grid.hx, cartesian_grid.hy) / std::min(cartesian_grid.hx, cartesian_grid.hy);
    if (!(aspect <= max_cell_aspect))
      throw InputError(fmt::format("cells of hx = {} by hy = {} have the aspect ratio {:.3g}; at most {} is supported",
                                   cartesian_grid.hx, cartesian_grid.hy, aspect, max_cell_aspect));
    return;
  }
  const CylindricalOptions& o = cylindrical;
  CylindricalSolver::resolve_domain(cylindrical_grid, o);  // the grid and the vertical domain
  if (o.threads < 0) throw InputError("threads must be 0 (all cores) or positive");
  o.control.validate();
  // A user's solve control: at tol >= 1 the zero start already meets it (0 sweeps, "converged").
  if (!(o.control.tol < 1))
    throw InputError(fmt::format("tolerance {} must lie in (0, 1), the residual relative to the density's",
                                 o.control.tol));
  if (o.control.max_iter > SolveControl::max_sweeps || o.control.budget > SolveControl::max_sweeps)
    throw InputError(fmt::format("max_iter = {} and budget = {} may be at most {} sweeps per harmonic",
                                 o.control.max_iter, o.control.budget, SolveControl::max_sweeps));
  if (o.omega && !(*o.omega > 0 && *o.omega < 2))  // NaN too
    throw InputError(fmt::format("omega = {} is outside (0, 2), where SOR converges", *o.omega));
}

double SolverConfig::kept_radius() const {
  if (kind == SolverKind::polar) return diskgrav::kept_radius(polar_grid);
  return kind == SolverKind::cartesian ? diskgrav::kept_radius(cartesian_grid) : diskgrav::kept_radius(cylindrical_grid);
}

double SolverConfig::cell_size() const {
  if (kind == SolverKind::polar)
    return polar_grid.is_log() ? polar_grid.edge(polar_grid.nr) - polar_grid.edge(polar_grid.nr - 1) : polar_grid.hr;
  return kind == SolverKind::cartesian ? diskgrav::cell_size(cartesian_grid, {}) : cylindrical_grid.hr;
}

std::size_t SolverConfig::memory_bytes() const {
  if (kind == SolverKind::polar) return PolarSolver::memory_bytes(polar_grid, polar);
  return kind == SolverKind::cartesian ? cartesian_memory_bytes(cartesian_grid, cartesian)
                                       : CylindricalSolver::memory_bytes(cylindrical_grid, cylindrical);
}

std::unique_ptr<GravitySolver> make_solver(const SolverConfig& config) {
  config.validate();
  if (config.kind == SolverKind::cartesian) return make_cartesian_solver(config.cartesian_grid, config.cartesian);
  if (config.kind == SolverKind::polar) return std::make_unique<PolarSolver>(config.polar_grid, config.polar);
  return std::make_unique<CylindricalSolver>(config.cylindrical_grid, config.cylindrical);
}

namespace detail {

void require_kind(const SolverConfig& config, SolverKind kind, Precision precision, std::string_view type) {
  if (config.kind != kind || (kind == SolverKind::cartesian && config.cartesian.precision != precision))
    throw InputError(fmt::format("make_concrete_solver<{}>: the config is a {} solver{}", type,
                                 solver_kind_name(config.kind),
                                 config.kind == SolverKind::cartesian
                                     ? fmt::format(" in {} precision", precision_name(config.cartesian.precision))
                                     : ""));
}

}  // namespace detail

}  // namespace diskgrav
