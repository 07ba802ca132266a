// `diskgrav potential`: the potential and accelerations of a density grid read from HDF5, written to
// HDF5 atomically (DESIGN.md "Files"). Every input is checked before the solve; nothing is written on
// any error.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "diskgrav/atomic_output.hpp"
#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/memory.hpp"
#include "diskgrav/provenance.hpp"

namespace diskgrav {

namespace {

struct PotentialArgs {
  std::string input, output, sample, kernel = "lattice", accel = "fd", planner = "measure";
  double softening = 0;
  int threads = 0;
  bool verbose = false;
};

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

// Sample points: /points [n][2], each inside the interpolation region of the grid.
std::vector<Vec2> read_points(const std::string& path, const CartesianGrid& grid) {
  const H5File f = H5File::open_read(path);
  const Array2D a = f.read_2d("/points");
  if (a.cols != 2)
    throw InputError(fmt::format("{}: dataset '/points' has shape [{}][{}], expected [n][2]", path, a.rows, a.cols));
  std::vector<Vec2> pts(a.rows);
  for (std::size_t n = 0; n < a.rows; ++n) {
    pts[n] = {a.data[2 * n], a.data[2 * n + 1]};
    if (!cic_stencil(grid, pts[n].x, pts[n].y))
      throw InputError(fmt::format("{}: point {} at ({}, {}) lies outside the grid's interpolation region", path, n,
                                   pts[n].x, pts[n].y));
  }
  return pts;
}

void run_potential(const PotentialArgs& args) {
  // 1. Everything the run needs, checked before any work.
  const H5File in = H5File::open_read(args.input);
  const std::string grid_kind = in.read_string("grid");
  if (grid_kind == "cylindrical")
    throw InputError(args.input + ": cylindrical grids need the cylindrical solver, not built in this version");
  if (grid_kind != "cartesian")
    throw InputError(fmt::format("{}: attribute 'grid' = '{}', expected 'cartesian' or 'cylindrical'", args.input, grid_kind));
  // The shape first: a grid too large for memory is refused before anything is read or allocated.
  const std::vector<std::size_t> shape = in.shape("/sigma");
  if (shape.size() != 2)
    throw InputError(fmt::format("{}: dataset '/sigma' has rank {}, expected 2 ([ny][nx])", args.input, shape.size()));
  if (shape[0] < 3 || shape[1] < 3 || shape[0] > (1u << 30) || shape[1] > (1u << 30))
    throw InputError(fmt::format("{}: dataset '/sigma' has shape [{}][{}]; each side must be 3 .. 2^30", args.input,
                                 shape[0], shape[1]));
  CartesianGrid grid{static_cast<int>(shape[1]), static_cast<int>(shape[0]), finite_attribute(in, "x0"),
                     finite_attribute(in, "y0"), positive_attribute(in, "hx"), positive_attribute(in, "hy")};
  grid.validate();
  CartesianOptions options;
  options.kernel = parse_kernel(args.kernel, args.softening);
  options.accel = parse_accel(args.accel);
  options.planner = parse_planner(args.planner);
  options.threads = args.threads;
  if (args.threads < 0) throw InputError("--threads must be 0 (all cores) or positive");
  require_memory(CartesianSolver::memory_bytes(grid, options) + grid.cells() * sizeof(double),
                 fmt::format("Cartesian grid {} x {} (with the density read from {})", grid.nx, grid.ny, args.input));
  const Array2D sigma = in.read_2d("/sigma");
  const std::vector<Vec2> points = args.sample.empty() ? std::vector<Vec2>{} : read_points(args.sample, grid);
  AtomicOutput out(args.output);  // checks the output folder now

  // 2. Solve.
  CartesianSolver solver(grid, options);
  solver.load_grid(sigma.data);  // refuses non-finite or negative sigma
  const SolveReport report = solver.solve();
  const SolveReport accel_report = solver.solve_accelerations();
  std::vector<double> phi_at(points.size());
  std::vector<Vec2> g_at(points.size());
  solver.interpolate(points, phi_at, g_at);

  if (args.verbose) {
    // Median of five more solves of the same density (each consumes its load), against the median
    // of five bare pairs measured in this process with the same planner and threads.
    std::vector<double> times;
    for (int rep = 0; rep < 5; ++rep) {
      solver.load_grid(sigma.data);
      times.push_back(solver.solve().seconds);
    }
    std::sort(times.begin(), times.end());
    const double median = times[2];
    std::string phases;
    for (std::size_t p = 0; p < report.phases; ++p)
      phases += fmt::format("{}{} {:.4f}", p ? ", " : "", report.phase[p].name, report.phase[p].seconds);
    const double pair = time_fftw_pair(2 * grid.nx, 2 * grid.ny, options.planner, options.threads);
    fmt::print(stderr, "solve {:.4f} s, median of 5: {:.4f} s (first: {}); accelerations {:.4f} s; setup {:.3f} s\n",
               report.seconds, median, phases, accel_report.seconds, solver.setup_seconds());
    fmt::print(stderr, "bare FFTW r2c + c2r pair on the padded {} x {} grid, median of 5: {:.4f} s; "
               "solve / pair = {:.2f}\n", 2 * grid.nx, 2 * grid.ny, pair, median / pair);
    fmt::print(stderr, "peak resident memory {}\n", format_bytes(peak_rss_bytes()));
  }

  // 3. Write: everything into the temporary file, then one rename.
  {
    H5File f = H5File::create(out.temp_path());
    const std::vector<std::size_t> shape{sigma.rows, sigma.cols};
    f.write("/phi", solver.phi(), shape);
    f.write("/gx", solver.accel(0), shape);
    f.write("/gy", solver.accel(1), shape);
    std::vector<double> x(grid.nx), y(grid.ny);
    for (int i = 0; i < grid.nx; ++i) x[i] = grid.xc(i);
    for (int j = 0; j < grid.ny; ++j) y[j] = grid.yc(j);
    f.write("/x", x, {x.size()});
    f.write("/y", y, {y.size()});
    if (!points.empty()) {
      std::vector<double> g(2 * points.size());
      for (std::size_t n = 0; n < points.size(); ++n) {
        g[2 * n] = g_at[n].x;
        g[2 * n + 1] = g_at[n].y;
      }
      f.write("/phi_at", phi_at, {points.size()});
      f.write("/g_at", g, {points.size(), 2});
    }
    f.attribute("grid", std::string("cartesian"));
    f.attribute("x0", grid.x0);
    f.attribute("y0", grid.y0);
    f.attribute("hx", grid.hx);
    f.attribute("hy", grid.hy);
    f.attribute("solver", std::string(solver.name()));
    f.attribute("options", solver.options());
    f.attribute("kernel", std::string(kernel_name(options.kernel.kind)));
    f.attribute("softening", options.kernel.softening);
    f.attribute("sampling", std::string(sampling_name(solver.sampling())));
    f.attribute("accel", std::string(accel_method_name(options.accel)));
    f.attribute("planner", std::string(planner_name(options.planner)));
    f.attribute("iterations", static_cast<std::int64_t>(report.iterations));
    f.attribute("seconds", report.seconds);
    f.attribute("accel_seconds", accel_report.seconds);
    f.attribute("setup_seconds", solver.setup_seconds());
    f.attribute("mass", solver.loaded_mass());
    write_attributes(f, collect_provenance(Fftw::resolve_threads(options.threads)));
    f.close();
  }
  out.commit();
}

}  // namespace

void add_potential_command(CLI::App& app) {
  auto args = std::make_shared<PotentialArgs>();
  CLI::App* cmd = app.add_subcommand("potential", "Potential and accelerations of a density grid (HDF5 in, HDF5 out)");
  cmd->add_option("--input", args->input, "density file: /sigma [ny][nx] with grid, x0, y0, hx, hy attributes")->required();
  cmd->add_option("--output", args->output, "potential file, written atomically")->required();
  cmd->add_option("--kernel", args->kernel, "paper, cell-average, integrated, lattice, softened")->capture_default_str();
  cmd->add_option("--softening", args->softening, "softening length of the softened kernel");
  cmd->add_option("--accel", args->accel, "accelerations by finite differences of Phi (fd) or force kernels (kernel)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--planner", args->planner, "FFTW planner: estimate, measure, patient, exhaustive, wisdom-only")
      ->capture_default_str();
  cmd->add_option("--sample", args->sample, "points file: /points [n][2]; adds /phi_at and /g_at");
  cmd->add_flag("--verbose", args->verbose, "print the solve's phases and the bare FFTW pair time");
  cmd->callback([args] { run_potential(*args); });
}

std::vector<std::string> split_list(const std::string& s, const std::vector<std::string>& all) {
  if (s == "all") return all;
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find(',', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace diskgrav
