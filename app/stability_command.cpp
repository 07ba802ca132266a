// `diskgrav stability omega|warm-start|boundary`: runs one study of the cylindrical solver, prints its
// summary and writes it as JSON with provenance into --out (docs/stability.md).
#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <memory>

#include "commands.hpp"
#include "diskgrav/solver_factory.hpp"
#include "world.hpp"
#include "diskgrav/atomic_output.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/provenance.hpp"
#include "diskgrav/boundary_study.hpp"
#include "diskgrav/omega_study.hpp"
#include "diskgrav/warm_start_study.hpp"

namespace diskgrav {

namespace {

struct StabilityArgs {
  std::string study, out = "results/stability", planner = "measure";
  int nr = 64, nphi = 128, threads = 1;
  double radius = 2;
  // omega
  std::string harmonics = "0,1,8,64", omegas, disk = "clumps";
  double tol = 1e-10, refine_step = 0.002;
  long cap = 6000;
  // warm-start
  std::string budgets = "1,5,15", cases;
  long curve_sweeps = 600;
  int multipole_order = 2;
  // boundary
  std::string ratios = "1.25,1.5,2,2.5,3", orders = "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16";
  int cells_per_radius = 32;
  double disk_radius = 1;
};


StudyCylinder cylinder(const StabilityArgs& a) {
  StudyCylinder c;
  c.nr = a.nr;
  c.nphi = a.nphi;
  c.radius = a.radius;
  c.threads = a.threads;
  c.planner = parse_planner(a.planner);
  c.validate();
  return c;
}

std::string fmt_omega(double w) { return std::isfinite(w) ? fmt::format("{:.4f}", w) : std::string("-"); }

using Runner = std::function<nlohmann::json()>;

// Each study's configuration from the options, validated before anything is created or run.
Runner prepare_omega(const StabilityArgs& a) {
  OmegaConfig cfg;
  cfg.cylinder = cylinder(a);
  cfg.disk = a.disk;
  cfg.harmonics = parse_numbers<int>("--harmonics", a.harmonics);
  if (!a.omegas.empty()) cfg.omegas = parse_numbers<double>("--omegas", a.omegas);
  cfg.tol = a.tol;
  cfg.max_iter = a.cap;
  cfg.refine_step = a.refine_step;
  cfg.validate();
  (void)make_disk(cfg.disk);
  return [cfg] {
    fmt::print(
        "| m | rho_J | default omega | sweeps | scanned optimum | sweeps | distance "
        "|\n|---|---|---|---|---|---|---|\n");
    const OmegaStudy s = run_omega_study(cfg, [](const OmegaSeries& o) {
      fmt::print("| {} | {:.6f} | {:.4f} | {} | {} - {} | {} | {:.4f} |\n", o.m, o.jacobi_radius, o.default_omega,
                 o.default_iterations, fmt_omega(o.best_omega), fmt_omega(o.best_omega_end), o.best_iterations,
                 o.distance);
    });
    fmt::print(stderr, "  omega study: {:.1f} s\n", s.seconds);
    return to_json(s);
  };
}

Runner prepare_warm_start(const StabilityArgs& a) {
  WarmStartConfig cfg;
  cfg.cylinder = cylinder(a);
  cfg.multipole_order = a.multipole_order;
  cfg.budgets = parse_numbers<long>("--budgets", a.budgets);
  cfg.curve_sweeps = a.curve_sweeps;
  if (!a.cases.empty()) cfg.cases = split_list(a.cases, warm_start_case_names());
  cfg.validate();
  return [cfg] {
    fmt::print(
        "| case | floor | stale | start | error after budgets | sweeps/harmonic to floor | tol to floor: "
        "total (max) sweeps, s | Cartesian s |\n|---|---|---|---|---|---|---|---|\n");
    const WarmStartStudy s = run_warm_start_study(cfg, [](const WarmCase& c) {
      for (const StartResult* r : {&c.warm, &c.cold}) {
        std::string budgets;
        for (const BudgetPoint& b : r->budgets) budgets += fmt::format("{}: {:.2e} ", b.budget, b.error);
        fmt::print("| {} | {:.2e} | {:.2e} | {} | {}| {} | {:.0e}: {} ({}), {:.4f} | {:.4f} |\n", c.name, c.floor,
                   c.stale_error, r->start, budgets, r->budget_to_floor, r->to_floor.tol, r->to_floor.total_sweeps,
                   r->to_floor.max_sweeps, r->to_floor.seconds, c.cartesian.seconds);
      }
    });
    fmt::print(stderr, "  warm-start study: {:.1f} s (one sweep of every harmonic: {:.2e} s)\n", s.seconds,
               s.sweep_seconds);
    return to_json(s);
  };
}

Runner prepare_boundary(const StabilityArgs& a) {
  BoundaryConfig cfg;
  cfg.disk = a.disk;
  cfg.disk_radius = a.disk_radius;
  cfg.cells_per_radius = a.cells_per_radius;
  cfg.nphi = a.nphi;
  cfg.ratios = parse_numbers<double>("--ratios", a.ratios);
  cfg.orders = parse_numbers<int>("--orders", a.orders);
  cfg.threads = a.threads;
  cfg.planner = parse_planner(a.planner);
  cfg.validate();
  if (!make_disk(cfg.disk)->has_potential())
    throw InputError("disk '" + cfg.disk + "' has no exact potential to measure against");
  return [cfg] {
    fmt::print(
        "| R/R_disk | nr | floor (L2, r < R_disk) | order 2 | order 4 | order 8 | factor/order inside | "
        "on the faces | R_disk/R |\n|---|---|---|---|---|---|---|---|---|\n");
    const BoundaryStudy s = run_boundary_study(cfg, [](const BoundarySeries& b) {
      auto at = [&](int order) {
        for (const BoundaryRow& r : b.rows)
          if (r.order == order) return fmt::format("{:.2e}", r.boundary.l2);
        return std::string("-");
      };
      fmt::print("| {:.3g} | {} | {:.2e} | {} | {} | {} | {:.3f} | {:.3f} | {:.3f} |\n", b.ratio, b.nr, b.floor.l2,
                 at(2), at(4), at(8), b.fit_factor, b.value_fit_factor, b.disk_factor);
    });
    fmt::print(stderr, "  boundary study: {:.1f} s\n", s.seconds);
    return to_json(s);
  };
}

void run_stability_command(const StabilityArgs& a) {
  // Every rank would run the same serial study and write the same files.
  if (world().distributed()) throw InputError("diskgrav stability runs on one process; start it without mpirun");
  Runner run;
  std::string file;
  if (a.study == "omega")
    run = prepare_omega(a), file = "omega.json";
  else if (a.study == "warm-start")
    run = prepare_warm_start(a), file = "warm_start.json";
  else if (a.study == "boundary")
    run = prepare_boundary(a), file = "boundary.json";
  else
    throw InputError("unknown study '" + a.study + "' (known: omega, warm-start, boundary)");
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw InputError("--out " + a.out + ": cannot create the folder: " + ec.message());
  AtomicOutput out(std::filesystem::path(a.out) / file);  // the folder is checked before the run
  nlohmann::json doc = run();
  doc["provenance"] = to_json(collect_provenance(Fftw::resolve_threads(a.threads)));
  write_text_atomically(out, doc.dump(1) + "\n");
  fmt::print(stderr, "  wrote {}\n", out.final_path().string());
}

}  // namespace

void add_stability_command(CLI::App& app) {
  auto a = std::make_shared<StabilityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "stability", "Cylindrical solver studies: SOR omega scan, warm starts, multipole boundary (docs/stability.md)");
  cmd->add_option("study", a->study, "omega, warm-start or boundary")->required();
  cmd->add_option("--out", a->out, "output folder (created if missing)")->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads (0: all cores; 1 gives per-core timings)")->capture_default_str();
  cmd->add_option("--planner", a->planner, "FFTW planner")->capture_default_str();
  cmd->add_option("--nphi", a->nphi, "azimuthal cells (every study)")->capture_default_str();
  cmd->add_option("--disk", a->disk, "analytic disk of omega and boundary")->capture_default_str();
  const std::string cyl = "omega and warm-start: the cylinder (hz = hr, zmax = radius)";
  cmd->add_option("--nr", a->nr, "radial cells")->capture_default_str()->group(cyl);
  cmd->add_option("--radius", a->radius, "cylinder radius (the clumps disk's rim is at 1)")
      ->capture_default_str()
      ->group(cyl);
  const std::string omega = "omega";
  cmd->add_option("--harmonics", a->harmonics, "comma-separated harmonics m")->capture_default_str()->group(omega);
  cmd->add_option("--omegas", a->omegas, "comma-separated coarse scan in (0, 2) (default 0.05 .. 1.998)")->group(omega);
  cmd->add_option("--refine-step", a->refine_step, "refinement step around the optimum (0: none)")
      ->capture_default_str()
      ->group(omega);
  cmd->add_option("--tol", a->tol, "reduction of each harmonic's residual from its cold start")
      ->capture_default_str()
      ->group(omega);
  cmd->add_option("--cap", a->cap, "sweep cap (an omega needing more counts as not converging)")
      ->capture_default_str()
      ->group(omega);
  const std::string warm = "warm-start";
  cmd->add_option("--budgets", a->budgets, "fixed budgets, sweeps per harmonic")->capture_default_str()->group(warm);
  cmd->add_option("--curve-sweeps", a->curve_sweeps, "longest error-versus-sweeps curve")
      ->capture_default_str()
      ->group(warm);
  cmd->add_option("--multipole-order", a->multipole_order, "boundary order")->capture_default_str()->group(warm);
  cmd->add_option("--cases", a->cases, "comma-separated cases, or all (default all)")->group(warm);
  const std::string boundary = "boundary";
  cmd->add_option("--ratios", a->ratios, "cylinder radius / disk radius")->capture_default_str()->group(boundary);
  cmd->add_option("--orders", a->orders, "multipole orders")->capture_default_str()->group(boundary);
  cmd->add_option("--cells-per-radius", a->cells_per_radius, "disk radius / hr (hr fixed over the radii)")
      ->capture_default_str()
      ->group(boundary);
  cmd->add_option("--disk-radius", a->disk_radius, "the disk's radius")->capture_default_str()->group(boundary);
  cmd->callback([a] { run_stability_command(*a); });
}

}  // namespace diskgrav
