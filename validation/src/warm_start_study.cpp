// The `diskgrav stability warm-start` study (warm_start_study.hpp): per case, the direct answers
// before and after the change, SOR from warm and cold starts, and the Cartesian convolution's time.
#include "diskgrav/warm_start_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/reference.hpp"
#include "diskgrav/solver_factory.hpp"
#include "study_support.hpp"
#include "warm_start_cases.hpp"
#include "warm_start_run.hpp"

namespace diskgrav {

using study::Change;
using study::Clock;
using study::copy_of;
using study::domain_json;
using study::make_change;
using study::number;
using study::require_at_least;
using study::require_positive;
using study::seconds_since;
using study::WarmStartRun;

void WarmStartConfig::validate() const {
  cylinder.validate();
  require_at_least("multipole order", multipole_order, 0);
  if (budgets.empty()) throw InputError("no budgets given");
  for (long b : budgets) require_at_least("budget", b, 1);
  require_at_least("curve sweeps", curve_sweeps, 1);
  require_positive("max tol", max_tol);
  require_positive("min tol", min_tol);
  if (min_tol > max_tol) throw InputError(fmt::format("min tol = {} exceeds max tol = {}", min_tol, max_tol));
  require_at_least("max_iter", max_iter, 1);
  require_at_least("cartesian repeats", cartesian_repeats, 1);
  const auto known = warm_start_case_names();
  for (const auto& c : cases)
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw InputError("unknown warm-start case '" + c + "' (known: " + list + ")");
    }
}

std::vector<std::string> warm_start_case_names() { return study::case_names(); }

namespace {

// The Cartesian convolution on the matched grid: h = hr, the square [-R, R]^2 that covers the cylinder,
// with the default (lattice, point-sampled) kernel. Its cost is one FFT pair whatever the density or
// the previous solve.
CartesianTiming time_cartesian(const AnalyticDisk& disk, const StudyCylinder& cyl, int repeats) {
  CartesianTiming t;
  t.n = 2 * cyl.nr;
  const CartesianGrid grid = CartesianGrid::square(t.n, cyl.radius);
  t.h = grid.hx;
  auto solver = make_concrete_solver<CartesianSolver>(
      SolverConfig::of_grid(grid, {KernelSpec{}, AccelMethod::finite_difference, cyl.threads, cyl.planner}));
  t.kernel = std::string(kernel_name(solver.settings().kernel.kind));
  if (solver.sampling() != Sampling::point) throw std::logic_error("time_cartesian needs a point-sampled kernel");
  const Reference ref = point_reference(disk, grid);
  std::vector<double> times;
  for (int n = 0; n < repeats; ++n) {
    solver.load_grid(ref.sigma_point);
    times.push_back(solver.solve().seconds);
  }
  solver.solve_accelerations();
  t.error_l2 = measure_errors(solver.phi(), solver.accel(0), solver.accel(1), ref).phi_l2;
  std::sort(times.begin(), times.end());
  t.seconds = times[times.size() / 2];
  t.seconds_min = times.front();
  t.seconds_max = times.back();
  return t;
}

}  // namespace

WarmStartStudy run_warm_start_study(const WarmStartConfig& cfg, const std::function<void(const WarmCase&)>& progress) {
  cfg.validate();
  const auto t0 = Clock::now();
  const auto clumps = make_disk("clumps");
  const auto unit = make_disk("gaussian");
  const CylindricalGrid g = cfg.cylinder.grid();
  CylindricalOptions o = WarmStartRun::options(cfg);
  o.control.method = SolveMethod::direct;
  auto direct = make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(g, o));  // the converged answers: the same equations solved exactly

  WarmStartStudy study{cfg, direct.domain(), {}, 0, 0};
  std::vector<double> sweep_seconds;
  for (const std::string& name : cfg.cases.empty() ? warm_start_case_names() : cfg.cases) {
    const Change change = make_change(name, *clumps, *unit, g);
    WarmCase c;
    c.name = name;
    c.description = change.description;
    direct.load_profile(*change.before);
    const std::vector<double> before = copy_of(direct.density());
    direct.solve();
    const std::vector<double> stale = copy_of(direct.phi());
    direct.load_profile(*change.after);
    const std::vector<double> after = copy_of(direct.density());
    c.direct_seconds = direct.solve().seconds;
    const std::vector<double> reference = copy_of(direct.phi());
    c.change = plane_error(g, before, after).l2;
    c.stale_error = plane_error(g, stale, reference).l2;
    c.floor = plane_error(g, reference, exact_on_plane(*change.after, g)).l2;

    WarmStartRun run(cfg, g, before, after, reference, c.floor);
    c.warm = run.run(StartMode::warm, sweep_seconds);
    c.cold = run.run(StartMode::cold, sweep_seconds);
    c.cartesian = time_cartesian(*change.after, cfg.cylinder, cfg.cartesian_repeats);
    if (progress) progress(c);
    study.cases.push_back(std::move(c));
  }
  std::sort(sweep_seconds.begin(), sweep_seconds.end());
  study.sweep_seconds = sweep_seconds.empty() ? 0 : sweep_seconds[sweep_seconds.size() / 2];
  study.seconds = seconds_since(t0);
  return study;
}

namespace {

nlohmann::json to_json(const ToleranceRun& t) {
  return {{"tol", t.tol},
          {"total_sweeps", t.total_sweeps},
          {"max_sweeps", t.max_sweeps},
          {"m0_sweeps", t.m0_sweeps},
          {"error", number(t.error)},
          {"residual", number(t.residual)},
          {"seconds", t.seconds},
          {"harmonic_seconds", t.harmonic_seconds},
          {"reached", t.reached}};
}

nlohmann::json to_json(const StartResult& r) {
  nlohmann::json budgets = nlohmann::json::array();
  for (const BudgetPoint& b : r.budgets)
    budgets.push_back(
        {{"budget", b.budget}, {"error", number(b.error)}, {"residual", number(b.residual)}, {"seconds", b.seconds}});
  nlohmann::json curve = nlohmann::json::array();
  for (double e : r.curve) curve.push_back(number(e));
  return {{"start", r.start},
          {"budgets", budgets},
          {"curve", curve},
          {"budget_to_floor", r.budget_to_floor >= 0 ? nlohmann::json(r.budget_to_floor) : nlohmann::json(nullptr)},
          {"to_floor", to_json(r.to_floor)},
          {"default_tol", to_json(r.default_tol)}};
}

}  // namespace

nlohmann::json to_json(const WarmStartStudy& s) {
  nlohmann::json cases = nlohmann::json::array();
  for (const WarmCase& c : s.cases)
    cases.push_back({{"name", c.name},
                     {"description", c.description},
                     {"change", c.change},
                     {"stale_error", c.stale_error},
                     {"floor", c.floor},
                     {"direct_seconds", c.direct_seconds},
                     {"warm", to_json(c.warm)},
                     {"cold", to_json(c.cold)},
                     {"cartesian",
                      {{"n", c.cartesian.n},
                       {"h", c.cartesian.h},
                       {"kernel", c.cartesian.kernel},
                       {"seconds", c.cartesian.seconds},
                       {"seconds_min", c.cartesian.seconds_min},
                       {"seconds_max", c.cartesian.seconds_max},
                       {"error_l2", number(c.cartesian.error_l2)}}}});
  const WarmStartConfig& c = s.config;
  return {{"study", "warm-start"},
          {"grid", domain_json(s.domain)},
          {"config",
           {{"cylinder", to_json(c.cylinder)},
            {"multipole_order", c.multipole_order},
            {"budgets", c.budgets},
            {"curve_sweeps", c.curve_sweeps},
            {"max_tol", c.max_tol},
            {"min_tol", c.min_tol},
            {"max_iter", c.max_iter},
            {"cartesian_repeats", c.cartesian_repeats}}},
          {"sweep_seconds", s.sweep_seconds},
          {"seconds", s.seconds},
          {"cases", cases}};
}

}  // namespace diskgrav
