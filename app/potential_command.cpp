// `diskgrav potential`: the potential and accelerations of a density grid read from HDF5, written to
// HDF5 atomically (docs/design.md "Files"). The grid attribute picks the backend (Cartesian convolution or
// cylindrical angular FFT + SOR). Every input is checked before the solve; nothing is written on any
// error. Under mpirun with K > 1 ranks (or with --transform) the distributed backends run (docs/mpi.md):
// each rank reads only its rows of a Cartesian density, the results are gathered to rank 0, which
// writes the file once.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "diskgrav/atomic_output.hpp"
#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/memory.hpp"
#include "diskgrav/polar_solver.hpp"
#include "diskgrav/provenance.hpp"
#include "diskgrav/solver_factory.hpp"
#include "world.hpp"
#ifdef DISKGRAV_HAVE_MPI
#include "diskgrav/mpi_cartesian_solver.hpp"
#include "diskgrav/mpi_harmonic_exchange.hpp"
#endif

namespace diskgrav {

namespace {

struct PotentialArgs {
  std::string input, output, sample;
  SolverNames names;  // --kernel --accel --precision --planner --method, parsed by the factory
  std::string transform;  // distributed Cartesian transform; given: distributed even on one rank
  double softening = 0;
  int threads = 0;
  bool verbose = false;
  // Cylindrical options (issue text: --nz --zmax --multipole-order --omega --tol --max-iter --budget
  // --method --cold --softening) are bound straight into config.cylindrical; the density file gives
  // the kind and the grid, the factory the named options' enums (solver_config).
  bool cold = false;
  double omega = 0;  // used only when --omega is given (no sentinel: each harmonic's optimum otherwise)
  SolverConfig config;
  // The options of one grid kind only, to refuse by name those the input's grid does not use.
  CLI::Option* omega_option = nullptr;
  std::vector<CLI::Option*> cartesian_only, cylindrical_only;
};

// Every option given that the input's grid does not use, refused by name (a silently ignored
// --method or --kernel would make the user believe it acted).
void refuse_other_grid_options(const PotentialArgs& args, SolverKind kind) {
  const bool cartesian = kind == SolverKind::cartesian;
  std::string given;
  for (const CLI::Option* o : cartesian ? args.cylindrical_only : args.cartesian_only)
    if (o->count() > 0) given += (given.empty() ? "" : ", ") + o->get_name();
  if (!given.empty())
    throw InputError(fmt::format("{}: {} apply only to {} grids; this input is a {} grid", args.input, given,
                                 cartesian ? "cylindrical" : "Cartesian", cartesian ? "Cartesian" : "cylindrical"));
}

double positive_attribute(const H5File& f, const std::string& name) {
  const double v = f.read_double(name);
  if (!std::isfinite(v) || v <= 0)
    throw InputError(fmt::format("{}: attribute '{}' = {} must be positive and finite", f.path().string(), name, v));
  return v;
}

double finite_attribute(const H5File& f, const std::string& name) {
  const double v = f.read_double(name);
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: attribute '{}' is not finite", f.path().string(), name));
  return v;
}

// The shape of /sigma, [slow][fast], checked before anything is read.
std::vector<std::size_t> density_shape(const H5File& in) {
  const std::vector<std::size_t> shape = in.shape("/sigma");
  if (shape.size() != 2)
    throw InputError(fmt::format("{}: dataset '/sigma' has rank {}, expected 2", in.path().string(), shape.size()));
  if (shape[0] < 3 || shape[1] < 3 || shape[0] > (1u << 30) || shape[1] > (1u << 30))
    throw InputError(fmt::format("{}: dataset '/sigma' has shape [{}][{}]; each side must be 3 .. 2^30",
                                 in.path().string(), shape[0], shape[1]));
  return shape;
}

// Sample points: /points [n][2] (x, y). Points outside the solver's interpolation region are refused
// by interpolate(), after the solve but before anything is written.
std::vector<Vec2> read_points(const std::string& path) {
  if (path.empty()) return {};
  const H5File f = H5File::open_read(path);
  const Array2D a = f.read_2d("/points");
  if (a.cols != 2 || a.rows == 0)
    throw InputError(fmt::format("{}: dataset '/points' has shape [{}][{}], expected [n][2] with n >= 1", path,
                                 a.rows, a.cols));
  std::vector<Vec2> pts(a.rows);
  for (std::size_t n = 0; n < a.rows; ++n) pts[n] = {a.data[2 * n], a.data[2 * n + 1]};
  return pts;
}

// A backend made from the input file and the options, with what the output needs to describe it.
struct Backend {
  std::unique_ptr<GravitySolver> solver;
  double setup_seconds = 0;
  std::size_t padded_nx = 0, padded_ny = 0;  // Cartesian: the padded grid of the reference pair
  std::function<void(H5File&)> write_grid;   // coordinates and grid attributes of the output
  // The density of the solver's own cells (a distributed Cartesian rank: its rows only).
  std::function<std::vector<double>(const H5File&)> read_density;
  bool row_distributed = false;  // fields must be gathered to rank 0 for output
};

// The solver the density file's grid and the options describe, every name parsed and every field
// checked (SolverConfig::validate) before anything is built.
SolverKind grid_kind(const H5File& in, const std::string& input) {
  const std::string name = in.read_string("grid");
  if (name != "cartesian" && name != "cylindrical")  // "polar" is a method on cylindrical cells, not a grid
    throw InputError(fmt::format("{}: attribute 'grid' = '{}', expected 'cartesian' or 'cylindrical'",
                                 input, name));
  return parse_solver_kind(name);
}

// --method polar on a cylindrical density: the polar convolution solver on the same in-plane cells
// (docs/polar-solver.md), with the cell-integrated kernel.
SolverConfig polar_config(const PotentialArgs& args, const CylindricalGrid& grid) {
  if (args.softening != 0)
    throw InputError(fmt::format("--softening {} is not available with --method polar (the razor-thin cell kernel)",
                                 args.softening));
  PolarOptions o;
  o.threads = args.threads;
  return SolverConfig::of_grid(PolarGrid::uniform(grid), o);
}

SolverConfig solver_config(const PotentialArgs& args, SolverKind kind, const H5File& in,
                           const std::vector<std::size_t>& shape) {
  refuse_other_grid_options(args, kind);
  if (!(std::isfinite(args.softening) && args.softening >= 0))
    throw InputError(fmt::format("--softening {} must be finite and not negative", args.softening));
  SolverConfig c = args.config;
  if (kind == SolverKind::cartesian) {
    const CartesianGrid grid{static_cast<int>(shape[1]), static_cast<int>(shape[0]), finite_attribute(in, "x0"),
                             finite_attribute(in, "y0"), positive_attribute(in, "hx"), positive_attribute(in, "hy")};
    c.cartesian.kernel.softening = args.softening;
    c.cartesian.threads = args.threads;
    c = SolverConfig::of_grid(grid, c.cartesian);
  } else {
    CylindricalOptions& o = c.cylindrical;
    o.softening = args.softening;
    o.threads = args.threads;
    if (args.omega_option->count() > 0) o.omega = args.omega;
    o.control.start = args.cold ? StartMode::cold : StartMode::warm;
#ifdef DISKGRAV_HAVE_MPI
    if (world().distributed() && args.names.method != "polar")
      o.exchange = std::make_shared<MpiHarmonicExchange>(MPI_COMM_WORLD);
#endif
    const CylindricalGrid grid{static_cast<int>(shape[1]), static_cast<int>(shape[0]), positive_attribute(in, "hr")};
    c = args.names.method == "polar" ? polar_config(args, grid) : SolverConfig::of_grid(grid, o);
  }
  c.set_names(args.names);
  c.validate();
  return c;
}

Backend cartesian_backend(const PotentialArgs& args, const SolverConfig& config) {
  const CartesianGrid& grid = config.cartesian_grid;
  const CartesianOptions& options = config.cartesian;
  Backend b;
  if (world().distributed() || !args.transform.empty()) {
#ifdef DISKGRAV_HAVE_MPI
    if (options.precision != Precision::double_precision)
      throw InputError("--precision single: the distributed Cartesian solver is double precision only");
    const MpiTransform transform = parse_mpi_transform(args.transform.empty() ? "half" : args.transform);
    int started = 0;
    MPI_Initialized(&started);
    if (!started) throw InputError("--transform runs the distributed solver: start diskgrav with mpirun (-np 1 is fine)");
    auto solver = std::make_unique<MpiCartesianSolver>(grid, options, MPI_COMM_WORLD, transform);
    b.setup_seconds = solver->setup_seconds();
    const std::size_t row0 = solver->row_begin(), rows = solver->row_count();
    b.read_density = [row0, rows](const H5File& f) { return f.read_rows("/sigma", row0, rows).data; };
    b.row_distributed = true;
    b.solver = std::move(solver);
#else
    throw InputError("--transform needs a build with DISKGRAV_MPI=ON");
#endif
  } else {
    require_memory(config.memory_bytes() + grid.cells() * sizeof(double),
                   fmt::format("Cartesian grid {} x {} (with the density read from {})", grid.nx, grid.ny, args.input));
    auto solver = make_solver(config);
    b.setup_seconds = solver->setup_seconds();
    b.padded_nx = 2 * grid.nx;
    b.padded_ny = 2 * grid.ny;
    b.solver = std::move(solver);
  }
  b.write_grid = [grid, options = options](H5File& f) {
    std::vector<double> x(grid.nx), y(grid.ny);
    for (int i = 0; i < grid.nx; ++i) x[i] = grid.xc(i);
    for (int j = 0; j < grid.ny; ++j) y[j] = grid.yc(j);
    f.write("/x", x, {x.size()});
    f.write("/y", y, {y.size()});
    f.attribute("grid", std::string("cartesian"));
    f.attribute("x0", grid.x0);
    f.attribute("y0", grid.y0);
    f.attribute("hx", grid.hx);
    f.attribute("hy", grid.hy);
    f.attribute("kernel", std::string(kernel_name(options.kernel.kind)));
    f.attribute("softening", options.kernel.softening);
    f.attribute("accel", std::string(accel_method_name(options.accel)));
    f.attribute("precision", std::string(precision_name(options.precision)));
  };
  return b;
}

Backend cylindrical_backend(const PotentialArgs& args, const SolverConfig& config) {
  const CylindricalGrid& grid = config.cylindrical_grid;
  require_memory(config.memory_bytes() + grid.cells() * sizeof(double),
                 fmt::format("cylindrical grid {} x {} (with the density read from {})", grid.nr, grid.nphi, args.input));
  std::unique_ptr<GravitySolver> solver = make_solver(config);
  const auto* cyl = static_cast<const CylindricalSolver*>(solver.get());  // config.kind is cylindrical
  Backend b;
  b.setup_seconds = solver->setup_seconds();
  b.write_grid = [grid, cyl](H5File& f) {
    std::vector<double> r(grid.nr), phi(grid.nphi), omega(cyl->harmonic_count());
    std::vector<std::int64_t> iterations(cyl->harmonic_count());
    for (int i = 0; i < grid.nr; ++i) r[i] = grid.rc(i);
    for (int k = 0; k < grid.nphi; ++k) phi[k] = grid.phic(k);
    for (int m = 0; m < cyl->harmonic_count(); ++m) {
      omega[m] = cyl->omega(m);
      iterations[m] = cyl->harmonic_status(m).iterations;
    }
    f.write("/r", r, {r.size()});
    f.write("/phi_angle", phi, {phi.size()});
    f.write("/sor_omega_per_harmonic", omega, {omega.size()});
    f.write("/iterations_per_harmonic", iterations, {iterations.size()});
    const auto& s = cyl->settings();
    f.attribute("grid", std::string("cylindrical"));
    f.attribute("hr", grid.hr);
    f.attribute("nz", static_cast<std::int64_t>(cyl->domain().nz));
    f.attribute("hz", cyl->domain().hz);
    f.attribute("zmax", cyl->domain().zmax());
    f.attribute("multipole_order", static_cast<std::int64_t>(s.multipole_order));
    f.attribute("method", std::string(solve_method_name(cyl->control().method)));
    f.attribute("sor_omega", s.omega.value_or(cyl->omega(0)));
    f.attribute("softening", s.softening);
    f.attribute("budget", static_cast<std::int64_t>(cyl->control().budget));
    f.attribute("tol", cyl->control().tol);
  };
  b.solver = std::move(solver);
  return b;
}

// The polar solver on a cylindrical density's cells: the output describes the same cells as the
// cylindrical solver's, with method "polar" and the kernel.
Backend polar_backend(const PotentialArgs& args, const SolverConfig& config) {
  const PolarGrid& grid = config.polar_grid;
  if (world().distributed()) throw InputError("--method polar has no distributed version: run it on one rank");
  require_memory(config.memory_bytes() + grid.cells() * sizeof(double),
                 fmt::format("polar grid {} x {} (with the density read from {})", grid.nr, grid.nphi, args.input));
  Backend b;
  b.solver = make_solver(config);
  b.setup_seconds = b.solver->setup_seconds();
  b.write_grid = [grid, kernel = config.polar.kernel](H5File& f) {
    std::vector<double> r(grid.nr), phi(grid.nphi);
    for (int i = 0; i < grid.nr; ++i) r[i] = grid.rc(i);
    for (int k = 0; k < grid.nphi; ++k) phi[k] = grid.phic(k);
    f.write("/r", r, {r.size()});
    f.write("/phi_angle", phi, {phi.size()});
    f.attribute("grid", std::string("cylindrical"));
    f.attribute("hr", grid.hr);
    f.attribute("method", std::string("polar"));
    f.attribute("kernel", kernel.describe());
  };
  return b;
}

// What the solve gave: its reports and Phi, g at the sample points.
struct Solved {
  SolveReport report, accel_report;
  std::vector<Vec2> points;
  std::vector<double> phi_at;
  std::vector<Vec2> g_at;
};

// --verbose: the solve's phases, a median of five more Cartesian solves (serially against the bare
// FFTW pair) and the peak resident memory (per rank).
void print_verbose(const PotentialArgs& args, const SolverConfig& config, Backend& backend,
                   const std::vector<double>& sigma, const Solved& solved) {
  GravitySolver& solver = *backend.solver;
  const SolveReport& report = solved.report;
  const SolveReport& accel_report = solved.accel_report;
  const bool print = world().root();
  std::string phases;
  for (std::size_t p = 0; p < report.phases; ++p)
    phases += fmt::format("{}{} {:.4f}", p ? ", " : "", report.phase[p].name, report.phase[p].seconds);
  if (print)
    fmt::print(stderr, "solve {:.4f} s ({}); {} iterations, residual {:.2e}; accelerations {:.4f} s; setup {:.3f} s; "
               "{} ranks\n", report.seconds, phases, report.iterations, report.residual, accel_report.seconds,
               backend.setup_seconds, world().size);
  if (config.kind == SolverKind::cartesian) {
    // Median of five more solves of the same density (each consumes its load); serially also against
    // the median of five bare pairs measured in this process with the same planner and threads.
    std::vector<double> times;
    for (int rep = 0; rep < 5; ++rep) {
      solver.load_grid(sigma);
      times.push_back(solver.solve().seconds);
    }
    std::sort(times.begin(), times.end());
    if (backend.padded_nx == 0) {
      if (print) fmt::print(stderr, "median of 5 solves {:.4f} s (slowest rank of {})\n", times[2], world().size);
    } else {
      const double pair = fftw_pair_seconds(config.cartesian.precision, static_cast<int>(backend.padded_nx),
                                            static_cast<int>(backend.padded_ny), config.cartesian.planner,
                                            args.threads);
      if (print)
        fmt::print(stderr, "median of 5 solves {:.4f} s; bare FFTW r2c + c2r pair on the padded {} x {} grid, "
                   "median of 5: {:.4f} s; solve / pair = {:.2f}\n", times[2], backend.padded_nx, backend.padded_ny,
                   pair, times[2] / pair);
    }
  }
  const std::vector<double> peaks = all_values(static_cast<double>(peak_rss_bytes()));
  std::string per_rank;
  for (double b : peaks) per_rank += (per_rank.empty() ? "" : ", ") + format_bytes(static_cast<std::size_t>(b));
  if (print) fmt::print(stderr, "peak resident memory {}{}\n", world().distributed() ? "per rank " : "", per_rank);
}

// 3. Write, on rank 0: everything into the temporary file, then one rename. A slab-distributed field
// is gathered to rank 0 one at a time, so rank 0 holds one whole field beyond its slab.
void write_results(const PotentialArgs& args, const Backend& backend, const std::vector<std::size_t>& shape,
                   const Solved& solved, AtomicOutput* out) {
  const GravitySolver& solver = *backend.solver;
  const SolveReport& report = solved.report;
  const SolveReport& accel_report = solved.accel_report;
  const std::vector<Vec2>& points = solved.points;
  const std::vector<double>& phi_at = solved.phi_at;
  const std::vector<Vec2>& g_at = solved.g_at;
  std::unique_ptr<H5File> f;
  on_root([&] { f = std::make_unique<H5File>(H5File::create(out->temp_path())); });
  auto write_field = [&](const std::string& name, std::span<const double> local) {
    on_every_rank([&] {
      const std::vector<double> all = backend.row_distributed ? gather_field(local) : std::vector<double>{};
      if (world().root()) f->write(name, backend.row_distributed ? std::span<const double>(all) : local, {shape[0], shape[1]});
    });
  };
  write_field("/phi", solver.phi());
  write_field("/" + std::string(solver.accel_name(0)), solver.accel(0));
  write_field("/" + std::string(solver.accel_name(1)), solver.accel(1));
  on_root([&] {
    if (!points.empty()) {
      std::vector<double> g(2 * points.size());
      for (std::size_t n = 0; n < points.size(); ++n) {
        g[2 * n] = g_at[n].x;
        g[2 * n + 1] = g_at[n].y;
      }
      f->write("/phi_at", phi_at, {points.size()});
      f->write("/g_at", g, {points.size(), 2});
    }
    backend.write_grid(*f);
    f->attribute("solver", std::string(solver.name()));
    f->attribute("options", solver.options());
    f->attribute("sampling", std::string(sampling_name(solver.sampling())));
    f->attribute("planner", args.names.planner);
    f->attribute("iterations", static_cast<std::int64_t>(report.iterations));
    f->attribute("residual", report.residual);
    f->attribute("converged", static_cast<std::int64_t>(report.converged ? 1 : 0));
    f->attribute("seconds", report.seconds);
    f->attribute("accel_seconds", accel_report.seconds);
    f->attribute("setup_seconds", backend.setup_seconds);
    f->attribute("mass", solver.loaded_mass());
    write_attributes(*f, collect_provenance(Fftw::resolve_threads(args.threads), world().size));
    f->close();
    out->commit();
  });
}

void run_potential(const PotentialArgs& args) {
  // 1. Everything the run needs, checked before any work (on every rank alike: they read the same
  // files; what only rank 0 does, such as the output folder check, it shares through on_root).
  require_distinct_output(args.output, {{"--input", args.input}, {"--sample", args.sample}});
  const H5File in = H5File::open_read(args.input);
  const SolverKind kind = grid_kind(in, args.input);
  const std::vector<std::size_t> shape = density_shape(in);
  const std::vector<Vec2> points = read_points(args.sample);
  std::unique_ptr<AtomicOutput> out;
  on_root([&] { out = std::make_unique<AtomicOutput>(args.output); });  // checks the output folder now
  const SolverConfig config = solver_config(args, kind, in, shape);
  Backend backend = config.kind == SolverKind::cartesian ? cartesian_backend(args, config)
                    : config.kind == SolverKind::polar   ? polar_backend(args, config)
                                                         : cylindrical_backend(args, config);
  GravitySolver& solver = *backend.solver;
  std::vector<double> sigma;
  on_every_rank([&] { sigma = backend.read_density ? backend.read_density(in) : in.read_2d("/sigma").data; });

  // 2. Solve.
  solver.load_grid(sigma);  // refuses non-finite or negative sigma
  Solved solved{solver.solve(), solver.solve_accelerations(), points, std::vector<double>(points.size()),
                std::vector<Vec2>(points.size())};
  solver.interpolate(points, solved.phi_at, solved.g_at);  // refuses points outside the grid
  if (args.verbose) print_verbose(args, config, backend, sigma, solved);
  write_results(args, backend, shape, solved, out.get());
}


}  // namespace

void add_potential_command(CLI::App& app) {
  auto args = std::make_shared<PotentialArgs>();
  CLI::App* cmd = app.add_subcommand("potential", "Potential and accelerations of a density grid (HDF5 in, HDF5 out)");
  cmd->add_option("--input", args->input,
                  "density file: /sigma [ny][nx] with grid=cartesian, x0, y0, hx, hy, or [nphi][nr] with "
                  "grid=cylindrical, hr")
      ->required();
  cmd->add_option("--output", args->output, "potential file, written atomically")->required();
  cmd->add_option("--threads", args->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--planner", args->names.planner, "FFTW planner: estimate, measure, patient, exhaustive, wisdom-only")
      ->capture_default_str();
  cmd->add_option("--sample", args->sample, "points file: /points [n][2]; adds /phi_at and /g_at");
  cmd->add_option("--softening", args->softening,
                  "Cartesian: softening length of the softened kernel; cylindrical: Phi read at z = softening");
  cmd->add_flag("--verbose", args->verbose,
                "print the solve's phases, a median of 5 Cartesian solves (serially against the bare FFTW pair) "
                "and the peak resident memory (per rank under mpirun)");
  args->cartesian_only.push_back(cmd->add_option("--transform", args->transform,
                  "distributed Cartesian transform: fftw-mpi (FFTW's own 2D MPI plans) or half (only the data-carrying "
                  "half through each transpose, measured faster: docs/mpi.md); default half under mpirun with more than "
                  "one rank; given with one rank it runs the distributed solver there too"));
  auto* cart = "Cartesian grids";
  auto& cart_only = args->cartesian_only;
  cart_only.push_back(cmd->add_option("--kernel", args->names.kernel, "paper, cell-average, integrated, lattice, softened")
                          ->capture_default_str()->group(cart));
  cart_only.push_back(cmd->add_option("--accel", args->names.accel,
                                      "accelerations by finite differences of Phi (fd) or force kernels (kernel)")
                          ->capture_default_str()->group(cart));
  cart_only.push_back(cmd->add_option("--precision", args->names.precision,
                                      "transforms in double (fftw) or single (fftwf) precision")
                          ->capture_default_str()->group(cart));
  auto* cyl = "Cylindrical grids";
  auto& cyl_only = args->cylindrical_only;
  CylindricalOptions& o = args->config.cylindrical;
  const std::string sweeps = fmt::format("{}", SolveControl::max_sweeps);
  cyl_only.push_back(cmd->add_option("--nz", o.nz, "cells above the plane (default: zmax / hr)")->group(cyl));
  cyl_only.push_back(cmd->add_option("--zmax", o.zmax, "cylinder height (default: its radius nr hr)")->group(cyl));
  cyl_only.push_back(cmd->add_option("--multipole-order", o.multipole_order, "order of the boundary's multipole expansion")
                         ->capture_default_str()->group(cyl));
  args->omega_option = cmd->add_option("--omega", args->omega,
                                       "SOR over-relaxation in (0, 2) (not given: each harmonic's optimum)")->group(cyl);
  cyl_only.push_back(args->omega_option);
  cyl_only.push_back(cmd->add_option("--tol", o.control.tol, "relative residual to stop at, in (0, 1)")
                         ->capture_default_str()->group(cyl));
  cyl_only.push_back(cmd->add_option("--max-iter", o.control.max_iter,
                                     "sweeps per harmonic before the solve fails, 1 .. " + sweeps)
                         ->capture_default_str()->group(cyl));
  cyl_only.push_back(cmd->add_option("--budget", o.control.budget,
                                     "fixed-budget mode: exactly this many sweeps (1 .. " + sweeps + "), never fails")
                         ->group(cyl));
  cyl_only.push_back(cmd->add_option("--method", args->names.method, "sor, direct, or polar (the polar convolution solver on the same in-plane cells)")->capture_default_str()->group(cyl));
  cyl_only.push_back(cmd->add_flag("--cold", args->cold, "start from zero (a single solve starts cold anyway)")->group(cyl));
  cmd->callback([args] { run_potential(*args); });
}

}  // namespace diskgrav
