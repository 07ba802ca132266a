// The `diskgrav stability omega` study (omega_study.hpp): per harmonic, SOR sweeps from a cold start
// to a fixed reduction of its residual over a scan of omega, refined around the optimum and the default.
#include "diskgrav/omega_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"
#include "study_support.hpp"

namespace diskgrav {

using study::Clock;
using study::domain_json;
using study::number;
using study::require_at_least;
using study::require_positive;
using study::seconds_since;

std::vector<double> default_omega_scan() {
  std::vector<double> w;
  for (int n = 1; n <= 39; ++n) w.push_back(n / 20.0);
  for (double v : {1.96, 1.97, 1.98, 1.99, 1.995, 1.998}) w.push_back(v);
  return w;
}

void OmegaConfig::validate() const {
  cylinder.validate();
  for (double w : omegas)
    if (!(w > 0 && w < 2)) throw InputError(fmt::format("omega = {} is outside (0, 2), where SOR converges", w));
  if (harmonics.empty()) throw InputError("no harmonics to scan");
  for (int m : harmonics)
    if (m < 0 || m > cylinder.nphi / 2)
      throw InputError(fmt::format("harmonic m = {} is outside 0 .. nphi/2 = {}", m, cylinder.nphi / 2));
  if (!(refine_step >= 0 && refine_step < 1))
    throw InputError(fmt::format("refine step = {} must lie in [0, 1)", refine_step));
  require_at_least("refine steps", refine_steps, 0);
  require_positive("tol", tol);
  require_at_least("max_iter", max_iter, 1);
}

namespace {

// The scan of one harmonic m: sweeps from a cold start at each omega (each omega once), the optimal
// plateau of the scan, and the solver's default omega against it.
class HarmonicScan {
 public:
  HarmonicScan(CylindricalSolver& solver, const OmegaConfig& cfg, int m) : solver_(solver), cfg_(cfg), m_(m) {
    s_.m = m;
  }

  OmegaSeries run() {
    set_relative_tolerance();
    s_.jacobi_radius = solver_.jacobi_radius(m_);
    s_.default_omega = solver_.optimal_omega(m_);
    const OmegaPoint at_default = sweeps_at(s_.default_omega);
    s_.default_iterations = at_default.iterations;
    for (double w : cfg_.omegas.empty() ? default_omega_scan() : cfg_.omegas) visit(w);
    plateau();
    if (cfg_.refine_step > 0) refine();
    if (s_.best_iterations > cfg_.max_iter)
      s_.best_omega = s_.best_omega_end = std::numeric_limits<double>::quiet_NaN();  // nothing converged
    s_.distance = std::max({0.0, s_.best_omega - s_.default_omega, s_.default_omega - s_.best_omega_end});
    for (const auto& [key, p] : scanned_) s_.points.push_back(p);
    solver_.set_omega(m_, s_.default_omega);
    return std::move(s_);
  }

 private:
  // The solver stops harmonic m at its share of the global residual <= tol / sqrt(harmonics), so a
  // harmonic that carries little of the sources would stop after a sweep or two, in the transient of
  // SOR rather than at its asymptotic rate. Each scan instead asks for the same reduction, cfg.tol, of
  // the harmonic's own cold-start residual (measured by a solve with an infinite tolerance: 0 sweeps).
  void set_relative_tolerance() {
    SolveControl control = solver_.control();
    control.tol = std::numeric_limits<double>::max();
    solver_.set_control(control);
    s_.initial_residual = solver_.solve_harmonic(m_).residual;
    if (!(s_.initial_residual > 0))
      throw InputError(
          fmt::format("harmonic m = {} carries no source on disk '{}': nothing to iterate", m_, cfg_.disk));
    control.tol = cfg_.tol * s_.initial_residual * std::sqrt(static_cast<double>(solver_.harmonic_count()));
    solver_.set_control(control);
  }

  // Sweeps at one omega; a SolveError past the cap marks an omega that does not converge in time.
  OmegaPoint sweeps_at(double w) {
    solver_.set_omega(m_, w);
    bool converged = true;
    try {
      solver_.solve_harmonic(m_);
    } catch (const SolveError&) {
      converged = false;
    }
    const HarmonicStatus& st = solver_.harmonic_status(m_);
    return OmegaPoint{w, st.iterations, st.residual, converged};
  }

  // Keyed by omega in units of 1e-9, so no omega runs twice.
  void visit(double w) {
    const long key = std::lround(w * 1e9);
    if (w > 0 && w < 2 && !scanned_.count(key)) scanned_.emplace(key, sweeps_at(w));
  }

  // The optimal plateau of the points so far: the fewest sweeps among converged omegas.
  void plateau() {
    s_.best_iterations = cfg_.max_iter + 1;
    for (const auto& [key, p] : scanned_) {
      if (!p.converged) continue;
      if (p.iterations < s_.best_iterations) {
        s_.best_iterations = p.iterations;
        s_.best_omega = s_.best_omega_end = p.omega;
      } else if (p.iterations == s_.best_iterations) {
        s_.best_omega_end = p.omega;
      }
    }
  }

  // Refine around the coarse plateau, which the scan's step can miss by up to a step, and around the
  // default, so that the chart shows both on the fine scale. The fine points are multiples of the
  // step, independent of the default (which is never scanned itself).
  void refine() {
    const double step = cfg_.refine_step, margin = cfg_.refine_steps * step;
    auto refine_range = [&](double lo, double hi) {
      for (long n = std::lround(std::ceil(lo / step)); n * step <= hi + 1e-12; ++n) visit(n * step);
    };
    if (s_.best_iterations <= cfg_.max_iter) refine_range(s_.best_omega - margin, s_.best_omega_end + margin);
    refine_range(s_.default_omega - margin, s_.default_omega + margin);
    plateau();
  }

  CylindricalSolver& solver_;
  const OmegaConfig& cfg_;
  int m_;
  OmegaSeries s_;
  std::map<long, OmegaPoint> scanned_;
};

}  // namespace

OmegaStudy run_omega_study(const OmegaConfig& cfg, const std::function<void(const OmegaSeries&)>& progress) {
  cfg.validate();
  const auto t0 = Clock::now();
  const auto disk = make_disk(cfg.disk);
  CylindricalOptions o = cfg.cylinder.options();
  o.control.start = StartMode::cold;  // every count from zero, so that counts at different omegas compare
  o.control.tol = cfg.tol;
  o.control.max_iter = cfg.max_iter;
  auto solver = make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(cfg.cylinder.grid(), o));
  solver.load_profile(*disk);

  OmegaStudy study{cfg, solver.domain(), disk->description(), {}, 0};
  for (int m : cfg.harmonics) {
    OmegaSeries s = HarmonicScan(solver, cfg, m).run();
    if (progress) progress(s);
    study.series.push_back(std::move(s));
  }
  study.seconds = seconds_since(t0);
  return study;
}

nlohmann::json to_json(const OmegaStudy& s) {
  nlohmann::json series = nlohmann::json::array();
  for (const OmegaSeries& o : s.series) {
    nlohmann::json points = nlohmann::json::array();
    for (const OmegaPoint& p : o.points)
      points.push_back({{"omega", p.omega},
                        {"iterations", p.iterations},
                        {"residual", number(p.residual)},
                        {"converged", p.converged}});
    series.push_back({{"m", o.m},
                      {"initial_residual", o.initial_residual},
                      {"jacobi_radius", o.jacobi_radius},
                      {"default_omega", o.default_omega},
                      {"default_iterations", o.default_iterations},
                      {"best_omega", number(o.best_omega)},
                      {"best_omega_end", number(o.best_omega_end)},
                      {"best_iterations", o.best_iterations},
                      {"distance", number(o.distance)},
                      {"points", points}});
  }
  const OmegaConfig& c = s.config;
  return {{"study", "omega"},
          {"grid", domain_json(s.domain)},
          {"disk", c.disk},
          {"disk_description", s.disk_description},
          {"config",
           {{"cylinder", to_json(c.cylinder)},
            {"harmonics", c.harmonics},
            {"tol", c.tol},
            {"max_iter", c.max_iter},
            {"start", "cold"},
            {"stop", "harmonic residual <= tol x its cold-start residual"},
            {"refine_step", c.refine_step},
            {"refine_steps", c.refine_steps},
            {"omegas", c.omegas.empty() ? default_omega_scan() : c.omegas}}},
          {"seconds", s.seconds},
          {"series", series}};
}

}  // namespace diskgrav
