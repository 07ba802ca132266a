// The accuracy harness: solver rows against the exact references (reference.hpp), orders, tables.
#include "diskgrav/accuracy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"
#include "diskgrav/warm_start.hpp"

namespace diskgrav {

CylindricalGrid matched_cylinder(const AnalyticDisk& disk, int n) {
  const double h = 2 * disk.extent() / n;
  const double r_disk = std::min(disk.support_radius(), disk.extent());
  const int nr = static_cast<int>(std::lround(2 * r_disk / h));
  const int nphi = 1 << static_cast<int>(std::lround(std::log2(2 * std::numbers::pi * r_disk / h)));
  return {nr, nphi, h};
}

namespace {

double order(double coarse, double fine) {
  if (!(coarse > 0 && fine > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::log2(coarse / fine);
}

// Fills the order columns from the previous row of the same solver, disk and kernel/method.
void set_orders(AccuracyRow& row, const std::vector<AccuracyRow>& rows) {
  row.order_phi = row.order_g = std::numeric_limits<double>::quiet_NaN();
  for (auto it = rows.rbegin(); it != rows.rend(); ++it)
    if (it->solver == row.solver && it->disk == row.disk && it->kernel == row.kernel &&
        it->precision == row.precision && it->start == row.start && it->budget == row.budget && it->n < row.n) {
      const double ratio = std::log2(static_cast<double>(row.n) / it->n);
      row.order_phi = order(it->err.phi_l2, row.err.phi_l2) / ratio;
      row.order_g = order(it->err.g_p90, row.err.g_p90) / ratio;
      return;
    }
}

double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The part of a row every solver fills the same way, after its potential solve: names, resolution,
// the accelerations (timed) and the errors against the reference.
AccuracyRow measured_row(GravitySolver& solver, double setup_seconds, const AnalyticDisk& disk,
                         const Reference& ref, int n, double h, const Distribution& dist) {
  AccuracyRow row;
  row.solver = std::string(solver.name());
  row.disk = disk.name();
  row.sampling = std::string(sampling_name(solver.sampling()));
  row.n = n;
  row.h = h;
  row.accel_seconds = solver.solve_accelerations().seconds;
  if (dist.whole)
    row.err = measure_errors(dist.whole(solver, solver.phi()), dist.whole(solver, solver.accel(0)),
                             dist.whole(solver, solver.accel(1)), ref);
  else
    row.err = measure_errors(solver.phi(), solver.accel(0), solver.accel(1), ref);
  row.setup_seconds = setup_seconds;
  return row;
}

// One Cartesian row: the median solve time of repeated solves (each consumes its loaded density):
// seven while a solve is quick (noise dominates there), three beyond 0.1 s.
AccuracyRow cartesian_row(const AnalyticDisk& disk, int n, const CartesianGrid& grid, const Reference& plain,
                          const Reference& ref, const KernelSpec& kernel, Precision precision,
                          const AccuracyConfig& cfg) {
  const CartesianOptions options{kernel, cfg.accel, cfg.threads, cfg.planner, precision};
  const Distribution& dist = cfg.distribution;
  double setup_seconds = 0;
  std::unique_ptr<GravitySolver> solver;
  if (dist.cartesian) {
    solver = dist.cartesian(grid, options, setup_seconds);
  } else {
    solver = make_solver(SolverConfig::of_grid(grid, options));
    setup_seconds = solver->setup_seconds();
  }
  const std::vector<double>& sigma = solver->sampling() == Sampling::point ? plain.sigma_point : plain.sigma_average;
  std::vector<double> times;
  while (times.size() < (times.empty() || times[0] < 0.1 ? 7u : 3u)) {
    solver->load_grid(dist.own ? dist.own(*solver, sigma) : std::span<const double>(sigma));
    times.push_back(solver->solve().seconds);
  }
  AccuracyRow row = measured_row(*solver, setup_seconds, disk, ref, n, grid.hx, dist);
  row.precision = std::string(precision_name(precision));
  row.kernel = std::string(kernel_name(kernel.kind));
  row.accel = std::string(accel_method_name(cfg.accel));
  row.grid = std::to_string(n) + "x" + std::to_string(n);
  row.solve_seconds = median(times);
  return row;
}

CylindricalOptions cylindrical_options(SolveMethod method, int order, const AccuracyConfig& cfg) {
  CylindricalOptions o;
  o.threads = cfg.threads;
  o.planner = cfg.planner;
  o.multipole_order = order;
  o.control.method = method;
  o.control.start = StartMode::cold;  // the cost of a solve without a previous step
  o.control.tol = cfg.tol;
  o.exchange = cfg.distribution.exchange;  // the whole plane on every rank: nothing to pick or collect
  return o;
}

// A cylindrical row from the solve just made (its report) against `ref`.
AccuracyRow cylindrical_measured(CylindricalSolver& solver, const SolveReport& report, const AnalyticDisk& disk,
                                 int n, const Reference& ref, SolveMethod method, int order) {
  const long iterations = report.iterations;
  const double seconds = report.seconds;
  AccuracyRow row = measured_row(solver, solver.setup_seconds(), disk, ref, n, solver.grid().hr, {});
  row.kernel = fmt::format("{} o{}", solve_method_name(method), order);
  row.accel = "fd";
  row.grid = fmt::format("{}x{}x{}", solver.grid().nr, solver.grid().nphi, solver.domain().nz);
  row.iterations = iterations;
  row.solve_seconds = seconds;
  return row;
}

// One cylindrical row: a cold solve of the matched grid to the tolerance, or the direct method.
AccuracyRow cylindrical_row(const AnalyticDisk& disk, int n, const CylindricalGrid& grid, const Reference& ref,
                            SolveMethod method, int order, const AccuracyConfig& cfg) {
  auto solver =
      make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(grid, cylindrical_options(method, order, cfg)));
  solver.load_grid(ref.sigma_average);
  AccuracyRow row = cylindrical_measured(solver, solver.solve(), disk, n, ref, method, order);
  if (method == SolveMethod::sor) row.start = "cold";
  return row;
}

// The warm rows of one multipole order: per budget, the converged solution of the density (`ref`'s) is
// the previous step (warm_start.hpp's prime_warm_start: the direct method, the limit of SOR to the
// tolerance), the density turned by cfg.warm_rotation (`turned`'s) is loaded and SOR runs exactly
// `budget` sweeps per harmonic from it. Errors against the turned disk's reference, time the SOR solve.
std::vector<AccuracyRow> warm_rows(const AnalyticDisk& disk, int n, const CylindricalGrid& grid, const Reference& ref,
                                   const Reference& turned, int order, const AccuracyConfig& cfg) {
  auto solver =
      make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(grid, cylindrical_options(SolveMethod::sor, order, cfg)));
  std::vector<AccuracyRow> rows;
  for (long budget : cfg.warm_iterations) {
    prime_warm_start(solver, ref.sigma_average, turned.sigma_average);
    const SolveReport& report = solve_sor_warm(solver, cfg.tol, budget, solver.control().max_iter);
    AccuracyRow row = cylindrical_measured(solver, report, disk, n, turned, SolveMethod::sor, order);
    row.start = "warm";
    row.budget = budget;
    rows.push_back(row);
  }
  return rows;
}

// The disks of the configuration; InputError for one without an exact potential, and for a resolution,
// warm budget or warm rotation that cannot run.
std::vector<std::unique_ptr<AnalyticDisk>> checked_disks(const AccuracyConfig& cfg) {
  std::vector<std::unique_ptr<AnalyticDisk>> disks;
  for (const auto& d : cfg.disks) {
    disks.push_back(make_disk(d));
    if (!disks.back()->has_potential())
      throw InputError("disk '" + d + "' has no exact potential: it cannot be an accuracy reference");
  }
  for (int n : cfg.ns)
    if (n < 8) throw InputError("resolution n = " + std::to_string(n) + " is below 8");
  for (long b : cfg.warm_iterations)
    if (b < 1) throw InputError("warm budget " + std::to_string(b) + " must be at least 1 sweep");
  if (!std::isfinite(cfg.warm_rotation)) throw InputError("the warm rotation must be finite");
  return disks;
}

}  // namespace

std::vector<AccuracyRow> run_accuracy(const AccuracyConfig& cfg,
                                      const std::function<void(const AccuracyRow&)>& progress) {
  std::vector<KernelSpec> kernels;
  for (const auto& k : cfg.kernels) kernels.push_back(parse_kernel(k, cfg.softening));
  std::vector<SolveMethod> methods;
  for (const auto& m : cfg.methods) methods.push_back(parse_solve_method(m));
  const std::vector<std::unique_ptr<AnalyticDisk>> disks = checked_disks(cfg);
  std::vector<AccuracyRow> rows;
  std::map<std::pair<int, Precision>, double> pair_seconds;
  auto finish = [&](AccuracyRow row, const AnalyticDisk& disk) {
    row.mass_outside = disk.mass_outside_extent();
    set_orders(row, rows);
    rows.push_back(row);
    if (progress) progress(rows.back());
  };
  for (const auto& disk : disks) {
    for (int n : cfg.ns) {
      if (cfg.cartesian) {
        const CartesianGrid grid = CartesianGrid::square(n, disk->extent());
        const Reference plain = reference_on(*disk, grid);
        for (const KernelSpec& kernel : kernels) {
          if (!has_reference(*disk, kernel.kind)) continue;
          const Reference softened =
              kernel.kind == KernelKind::softened ? reference_on(*disk, grid, kernel.softening) : Reference{};
          const Reference& ref = kernel.kind == KernelKind::softened ? softened : plain;
          for (Precision precision : cfg.precisions) {
            double& pair = pair_seconds[{n, precision}];
            if (pair == 0) pair = fftw_pair_seconds(precision, 2 * n, 2 * n, cfg.planner, cfg.threads, 3);
            AccuracyRow row = cartesian_row(*disk, n, grid, plain, ref, kernel, precision, cfg);
            row.fftw_pair_seconds = pair;
            finish(row, *disk);
          }
        }
      }
      if (cfg.cylindrical && n <= cfg.cylindrical_max_n) {
        const CylindricalGrid grid = matched_cylinder(*disk, n);
        const Reference ref = reference_on(*disk, grid);
        for (SolveMethod method : methods)
          for (int order : cfg.multipole_orders) finish(cylindrical_row(*disk, n, grid, ref, method, order, cfg), *disk);
        if (!cfg.warm_iterations.empty()) {
          const auto turned_disk = rotated_disk(*disk, cfg.warm_rotation);
          const Reference turned = reference_on(*turned_disk, grid);
          for (int order : cfg.multipole_orders)
            for (const AccuracyRow& row : warm_rows(*disk, n, grid, ref, turned, order, cfg)) finish(row, *disk);
        }
      }
    }
  }
  return rows;
}

std::string method_label(const AccuracyRow& row) {
  return row.start == "warm" ? fmt::format("{} warm {}", row.kernel, row.budget) : row.kernel;
}

std::string markdown_table(const std::vector<AccuracyRow>& rows) {
  std::string s =
      "| solver | disk | kernel / method | precision | sampling | accel | n | grid | h | Phi L2 | Phi max | g p50 | g p90 | "
      "g p99 | g max | order Phi | order g90 | iterations | solve s | accel s | solve / FFTW pair |\n"
      "|---|---|---|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto ord = [](double o) { return std::isnan(o) ? std::string("") : fmt::format("{:.2f}", o); };
  for (const auto& r : rows)
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.3g} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} "
                     "| {} | {} | {} | {:.3f} | {:.3f} | {} |\n",
                     r.solver, r.disk, method_label(r), r.precision, r.sampling, r.accel, r.n, r.grid, r.h, r.err.phi_l2,
                     r.err.phi_max,
                     r.err.g_p50, r.err.g_p90, r.err.g_p99, r.err.g_max, ord(r.order_phi), ord(r.order_g),
                     r.iterations, r.solve_seconds, r.accel_seconds,
                     r.fftw_pair_seconds > 0 ? fmt::format("{:.2f}", r.solve_seconds / r.fftw_pair_seconds) : "");
  return s;
}

nlohmann::json to_json(const std::vector<AccuracyRow>& rows) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"solver", r.solver}, {"grid", r.grid}, {"iterations", r.iterations},
                   {"disk", r.disk}, {"kernel", r.kernel}, {"precision", r.precision}, {"sampling", r.sampling}, {"accel", r.accel},
                   {"n", r.n}, {"h", r.h}, {"phi_l2", num(r.err.phi_l2)}, {"phi_max", num(r.err.phi_max)},
                   {"g_p50", num(r.err.g_p50)}, {"g_p90", num(r.err.g_p90)}, {"g_p99", num(r.err.g_p99)},
                   {"g_max", num(r.err.g_max)}, {"force_cells", r.err.force_cells},
                   {"order_phi", num(r.order_phi)}, {"order_g90", num(r.order_g)},
                   {"solve_seconds", r.solve_seconds}, {"accel_seconds", r.accel_seconds},
                   {"setup_seconds", r.setup_seconds}, {"fftw_pair_seconds", r.fftw_pair_seconds},
                   {"mass_outside_grid", r.mass_outside},
                   {"start", r.start.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.start)},
                   {"budget", r.budget > 0 ? nlohmann::json(r.budget) : nlohmann::json(nullptr)}});
  return out;
}

}  // namespace diskgrav
