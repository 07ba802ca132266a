// `diskgrav accuracy`: solvers against analytic disks over resolutions; prints the table and writes it
// as JSON and Markdown with provenance. Under mpirun with K > 1 ranks the distributed solvers run
// (docs/mpi.md); rank 0 prints and writes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "diskgrav/accuracy.hpp"
#include "diskgrav/atomic_output.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"
#include "diskgrav/provenance.hpp"
#include "diskgrav/solver_factory.hpp"
#include "world.hpp"
#ifdef DISKGRAV_HAVE_MPI
#include "diskgrav/mpi_cartesian_solver.hpp"
#include "diskgrav/mpi_harmonic_exchange.hpp"
#include "diskgrav/mpi_session.hpp"
#endif

namespace diskgrav {

namespace {

#ifdef DISKGRAV_HAVE_MPI
// The harness over the ranks of MPI_COMM_WORLD: FFTW-MPI Cartesian slabs, harmonics over the ranks.
Distribution world_distribution() {
  Distribution d;
  d.cartesian = [](const CartesianGrid& grid, const CartesianOptions& options, double& setup_seconds) {
    if (options.precision != Precision::double_precision)
      throw InputError("--precision single: the distributed Cartesian solver is double precision only");
    auto solver = std::make_unique<MpiCartesianSolver>(grid, options, MPI_COMM_WORLD);
    setup_seconds = solver->setup_seconds();
    return std::unique_ptr<GravitySolver>(std::move(solver));
  };
  d.exchange = std::make_shared<MpiHarmonicExchange>(MPI_COMM_WORLD);
  d.own = [](const GravitySolver& s, std::span<const double> whole) {
    const auto& slab = dynamic_cast<const MpiCartesianSolver&>(s);
    return whole.subspan(static_cast<std::size_t>(slab.row_begin()) * slab.grid().nx, slab.cell_count());
  };
  d.whole = [](const GravitySolver&, std::span<const double> local) { return gather_to_all(MPI_COMM_WORLD, local); };
  return d;
}
#endif

struct AccuracyArgs {
  std::string disks = "maclaurin,maclaurin32,uniform,gaussian,exponential,kuzmin,clumps";
  std::string kernels = "all", ns = "256,512,1024", accel = "fd", planner = "measure", solver = "both";
  std::string methods = "sor,direct", multipole_orders = "2", precisions = "double";
  int cylindrical_max_n = 256;
  double tol = 1e-8;
  std::string warm_iterations;  // empty: no warm rows
  double warm_rotation = 0.01;
  std::string json, markdown;
  double softening = 0.02;
  int threads = 0;
};

// The largest Cartesian grid's solver and its fields (density, exact and computed Phi and g, errors:
// about eight n x n arrays), checked before anything is allocated.
void require_grid_memory(const std::vector<int>& ns) {
  const int n = *std::max_element(ns.begin(), ns.end());
  const SolverConfig config = SolverConfig::of_grid(CartesianGrid::square(n, 1.0));
  require_memory(config.memory_bytes() + 8 * config.cartesian_grid.cells() * sizeof(double),
                 fmt::format("--n {}: the Cartesian grid {} x {}", n, n, n));
}

// The harness configuration from the options; unknown names and bad values fail here, before the run.
AccuracyConfig accuracy_config(const AccuracyArgs& args) {
  if (args.solver != "cartesian" && args.solver != "cylindrical" && args.solver != "both")
    throw InputError("--solver '" + args.solver + "': expected cartesian, cylindrical or both");
  AccuracyConfig cfg;
  cfg.cartesian = args.solver != "cylindrical";
  cfg.cylindrical = args.solver != "cartesian";
  cfg.cylindrical_max_n = args.cylindrical_max_n;
  cfg.methods = split_list(args.methods, {"sor", "direct"});
  cfg.multipole_orders = parse_numbers<int>("--multipole-order", args.multipole_orders, 0);
  for (const auto& m : cfg.methods) (void)parse_solve_method(m);
  if (!(args.tol > 0 && args.tol < 1)) throw InputError(fmt::format("--tol {} must lie in (0, 1)", args.tol));
  cfg.tol = args.tol;
  if (!args.warm_iterations.empty()) cfg.warm_iterations = parse_numbers<long>("--warm-iterations", args.warm_iterations, 1);
  if (!std::isfinite(args.warm_rotation)) throw InputError("--warm-rotation must be finite");
  cfg.warm_rotation = args.warm_rotation;
  cfg.disks = split_list(args.disks, disk_names());
  cfg.kernels = split_list(args.kernels, kernel_names());
  cfg.ns = parse_numbers<int>("--n", args.ns, 8);
  require_grid_memory(cfg.ns);
  cfg.accel = parse_accel(args.accel);
  cfg.planner = parse_planner(args.planner);
  cfg.precisions.clear();
  for (const auto& p : split_list(args.precisions, {"double", "single"})) cfg.precisions.push_back(parse_precision(p));
  cfg.softening = args.softening;
  cfg.threads = args.threads;
#ifdef DISKGRAV_HAVE_MPI
  if (world().distributed()) cfg.distribution = world_distribution();
#endif
  for (const auto& d : cfg.disks) (void)make_disk(d);           // unknown names fail now, not later
  for (const auto& k : cfg.kernels) (void)parse_kernel(k, cfg.softening);
  return cfg;
}

// The table as JSON with the configuration and provenance.
void write_json(AtomicOutput& out, const AccuracyArgs& args, const AccuracyConfig& cfg,
                const Provenance& prov, const std::vector<AccuracyRow>& rows) {
  nlohmann::json doc{{"provenance", to_json(prov)},
                     {"config",
                      {{"solver", args.solver}, {"methods", cfg.methods}, {"multipole_orders", cfg.multipole_orders}, {"tol", cfg.tol},
                       {"cylindrical_max_n", cfg.cylindrical_max_n},
                       {"warm_iterations", cfg.warm_iterations}, {"warm_rotation", cfg.warm_rotation},
                       {"disks", cfg.disks}, {"kernels", cfg.kernels}, {"n", cfg.ns},
                       {"accel", args.accel}, {"planner", args.planner}, {"precision", args.precisions},
                       {"softening", cfg.softening}}},
                     {"rows", to_json(rows)}};
  write_text_atomically(out, doc.dump(1) + "\n");
}

// The table as Markdown: the command that made it, what the columns measure, then the table.
void write_markdown(AtomicOutput& out, const AccuracyArgs& args, const AccuracyConfig& cfg,
                    const Provenance& prov, const std::string& table) {
  std::string md = "# Accuracy of the gravity solvers on analytic disks\n\n";
  md += fmt::format("Generated by `diskgrav accuracy --solver {} --disk {} --kernel {} --n {} --accel {} --method {} "
                    "--multipole-order {} --tol {} --precision {}` at commit {} ({} build, {}, FFTW {}, {} threads on {}).\n\n",
                    args.solver, args.disks, args.kernels, args.ns, args.accel, args.methods, args.multipole_orders, args.tol,
                    args.precisions, prov.git_commit, prov.build_type, prov.compiler, prov.fftw_version, prov.threads, prov.cpu_model);
  md += "Phi errors over all cells of each solver's own grid (Cartesian: the square [-extent, extent]^2; "
        "cylindrical: the disk plane out to twice the disk radius); force error |g - g_exact| / |g_exact| "
        "over the cells inside the disk (infinite disks: within half the extent); orders from consecutive "
        "resolutions; times in wall seconds (solve = potential only; cylindrical: a cold start to the "
        "tolerance). Cylindrical rows use the grid matched to the Cartesian n: hr = h, radius twice the disk "
        "radius, nphi the power of two nearest 2 pi r_disk / h, nz = nr.\n\n";
  if (!cfg.warm_iterations.empty())
    md += fmt::format("Rows `sor oN warm K` (--warm-iterations {}): the density turned rigidly by {} rad, solved by SOR "
                      "from the converged solution of the unturned density with exactly K sweeps per harmonic, "
                      "against the turned disk's exact potential; solve s is that SOR solve alone.\n\n",
                      args.warm_iterations, cfg.warm_rotation);
  md += table;
  write_text_atomically(out, md);
}

void run_accuracy_command(const AccuracyArgs& args) {
  const AccuracyConfig cfg = accuracy_config(args);
  // Output folders checked before the (long) run.
  std::unique_ptr<AtomicOutput> json_out, md_out;
  on_root([&] {
    if (!args.json.empty()) json_out = std::make_unique<AtomicOutput>(args.json);
    if (!args.markdown.empty()) md_out = std::make_unique<AtomicOutput>(args.markdown);
  });

  const auto rows = run_accuracy(cfg, [](const AccuracyRow& r) {
    if (world().root())
      fmt::print(stderr, "  {:<11} {:<12} {:<13} n={:<5} {:<14} Phi L2 {:.2e}  g p90 {:.2e}  solve {:.3f} s\n", r.solver,
                 r.disk, method_label(r), r.n, r.grid, r.err.phi_l2, r.err.g_p90, r.solve_seconds);
  });
  const std::string table = markdown_table(rows);
  if (!world().root()) return;
  fmt::print("{}", table);

  const Provenance prov = collect_provenance(Fftw::resolve_threads(cfg.threads), world().size);
  if (json_out) write_json(*json_out, args, cfg, prov, rows);
  if (md_out) write_markdown(*md_out, args, cfg, prov, table);
}

}  // namespace

void add_accuracy_command(CLI::App& app) {
  auto args = std::make_shared<AccuracyArgs>();
  CLI::App* cmd = app.add_subcommand("accuracy", "Solver accuracy against analytic disks over resolutions");
  cmd->add_option("--disk", args->disks, "comma-separated disks, or all")->capture_default_str();
  cmd->add_option("--kernel", args->kernels, "comma-separated kernels, or all")->capture_default_str();
  cmd->add_option("--n", args->ns, "comma-separated grid sizes (n x n cells)")->capture_default_str();
  cmd->add_option("--solver", args->solver, "cartesian, cylindrical or both")->capture_default_str();
  cmd->add_option("--method", args->methods, "cylindrical methods: sor, direct (comma-separated)")
      ->capture_default_str();
  cmd->add_option("--multipole-order", args->multipole_orders, "cylindrical boundary orders (comma-separated)")
      ->capture_default_str();
  cmd->add_option("--tol", args->tol, "cylindrical SOR tolerance (relative residual)")->capture_default_str();
  cmd->add_option("--cylindrical-max-n", args->cylindrical_max_n,
                  "largest matched n for cylindrical rows (cost grows as nr nz nphi)")->capture_default_str();
  cmd->add_option("--warm-iterations", args->warm_iterations,
                  "cylindrical warm rows: SOR sweep budgets (comma-separated) after the density turns by --warm-rotation");
  cmd->add_option("--warm-rotation", args->warm_rotation, "rigid rotation (rad) before the warm solves")
      ->capture_default_str();
  cmd->add_option("--accel", args->accel, "fd or kernel")->capture_default_str();
  cmd->add_option("--softening", args->softening, "softening length of the softened kernel")->capture_default_str();
  cmd->add_option("--planner", args->planner, "FFTW planner")->capture_default_str();
  cmd->add_option("--precision", args->precisions, "Cartesian transform precisions: double, single (comma-separated)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--json", args->json, "write the table as JSON with provenance");
  cmd->add_option("--markdown", args->markdown, "write the table as Markdown with provenance");
  cmd->callback([args] { run_accuracy_command(*args); });
}

}  // namespace diskgrav
