// The `diskgrav stability boundary` study (boundary_study.hpp): per cylinder radius, the direct-sum
// boundary's solution (the infinite order) and each multipole order against it and the exact potential.
#include "diskgrav/boundary_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/multipole_boundary.hpp"
#include "diskgrav/solver_factory.hpp"
#include "direct_sum_boundary.hpp"
#include "study_support.hpp"

namespace diskgrav {

using study::boundary_value_error;
using study::Clock;
using study::copy_of;
using study::direct_sum_at;
using study::DirectSumBoundary;
using study::number;
using study::plane_error_json;
using study::require_at_least;
using study::require_positive;
using study::seconds_since;

void BoundaryConfig::validate() const {
  require_positive("disk radius", disk_radius);
  require_at_least("cells per disk radius", cells_per_radius, 4);
  require_at_least("nphi", nphi, 4);
  require_at_least("threads", threads, 0);
  if (ratios.empty()) throw InputError("no radius ratios given");
  for (double r : ratios)
    if (!(std::isfinite(r) && r > 1))
      throw InputError(fmt::format("radius ratio = {} must exceed 1: the cylinder must contain the disk", r));
  if (orders.empty()) throw InputError("no multipole orders given");
  for (int l : orders)
    if (l < 0 || l > MultipoleExpansion::max_order)
      throw InputError(fmt::format("multipole order = {} is outside 0 .. {}", l, MultipoleExpansion::max_order));
  require_positive("fit floor", fit_floor);
}

namespace {

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// One cylinder radius of the study: its grid, the direct solver's options, the density as the solver
// samples it, the disk's exact potential, and the direct-sum boundary over the same cell masses.
struct StudyGrid {
  CylindricalGrid g;
  CylindricalOptions o;
  CylinderDomain domain;
  std::vector<double> sigma, exact;
  std::shared_ptr<DirectSumBoundary> direct_sum;
};

StudyGrid study_grid(const BoundaryConfig& cfg, const AnalyticDisk& disk, double hr, int threads, double ratio) {
  const int nr = static_cast<int>(std::lround(ratio * cfg.cells_per_radius));
  StudyGrid c{{nr, cfg.nphi, hr}, {}, {}, {}, {}, {}};
  c.o.threads = cfg.threads;
  c.o.planner = cfg.planner;
  c.o.control.method = SolveMethod::direct;  // no iteration error: what is left is boundary + interior
  c.domain = CylindricalSolver::resolve_domain(c.g, c.o);
  {
    auto sampler = make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(c.g, c.o));
    sampler.load_profile(disk);
    c.sigma = copy_of(sampler.density());
  }
  c.exact = exact_on_plane(disk, c.g);
  c.direct_sum = std::make_shared<DirectSumBoundary>(c.domain, c.sigma, threads);
  return c;
}

// The infinite-order reference: the same grid solved with the direct sum over the same cell masses as
// the boundary.
std::vector<double> infinite_order_solution(const StudyGrid& c) {
  CylindricalOptions o = c.o;
  auto direct_sum = c.direct_sum;
  o.exact_boundary = [direct_sum](double r, double phi, double z) { return (*direct_sum)(r, phi, z); };
  auto infinite = make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(c.g, o));
  infinite.load_grid(c.sigma);
  infinite.solve();
  return copy_of(infinite.phi());
}

// The infinite order against the exact potential: inside the disk, over the cylinder, and the
// direct-sum boundary values on the side face in the plane; the mass radius of the moments.
void measure_floor(BoundarySeries& s, const StudyGrid& c, const std::vector<double>& reference,
                   const AnalyticDisk& disk, double disk_radius) {
  const CylindricalGrid& g = c.g;
  s.floor = plane_error(g, reference, c.exact, disk_radius);
  s.floor_l2_cylinder = plane_error(g, reference, c.exact).l2;
  double dmax = 0, vmax = 0;
  for (int k = 0; k < g.nphi; ++k) {
    const double x = s.radius * std::cos(g.phic(k)), y = s.radius * std::sin(g.phic(k)), v = disk.phi(x, y);
    dmax = std::max(dmax, std::abs(direct_sum_at(g, c.sigma, x, y, 0) - v));
    vmax = std::max(vmax, std::abs(v));
  }
  s.boundary_value_error = dmax / vmax;
  MultipoleExpansion moments(0);
  moments.compute(g, c.sigma);
  s.mass_radius = moments.mass_radius();
}

// One multipole order on the grid, against the infinite order and the exact potential.
BoundaryRow order_row(const StudyGrid& c, const std::vector<double>& reference, int order, double disk_radius) {
  CylindricalOptions o = c.o;
  o.multipole_order = order;
  auto solver = make_concrete_solver<CylindricalSolver>(SolverConfig::of_grid(c.g, o));
  solver.load_grid(c.sigma);
  solver.solve();
  BoundaryRow row;
  row.order = order;
  row.boundary = plane_error(c.g, solver.phi(), reference, disk_radius);
  row.error = plane_error(c.g, solver.phi(), c.exact, disk_radius);
  row.error_l2_cylinder = plane_error(c.g, solver.phi(), c.exact).l2;
  row.value_error = boundary_value_error(c.domain, c.sigma, order, *c.direct_sum);
  return row;
}

// The slopes of log10 error versus order. Order 1 adds nothing about the centre of mass (the dipole
// vanishes): the fits start at 2, and ignore errors below the fit floor.
void fit_orders(BoundarySeries& s, const BoundaryConfig& cfg) {
  std::vector<double> fit_x, fit_y, value_x, value_y;
  for (const BoundaryRow& row : s.rows) {
    if (row.order >= 2 && row.boundary.l2 > cfg.fit_floor) {
      fit_x.push_back(row.order);
      fit_y.push_back(std::log10(row.boundary.l2));
    }
    if (row.order >= 2 && row.value_error > cfg.fit_floor) {
      value_x.push_back(row.order);
      value_y.push_back(std::log10(row.value_error));
    }
  }
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  s.fit_points = static_cast<int>(fit_x.size());
  s.fit_slope = fit_x.size() >= 2 ? slope(fit_x, fit_y) : none;
  s.fit_factor = std::pow(10.0, s.fit_slope);
  s.value_fit_slope = value_x.size() >= 2 ? slope(value_x, value_y) : none;
  s.value_fit_factor = std::pow(10.0, s.value_fit_slope);
  s.expected_factor = s.mass_radius / s.radius;
  s.disk_factor = cfg.disk_radius / s.radius;
}

BoundarySeries boundary_series(const BoundaryConfig& cfg, const AnalyticDisk& disk, double hr, int threads,
                               double ratio) {
  const StudyGrid c = study_grid(cfg, disk, hr, threads, ratio);
  BoundarySeries s;
  s.radius = c.g.radius();
  s.ratio = s.radius / cfg.disk_radius;
  s.nr = c.g.nr;
  s.nz = c.domain.nz;
  const std::vector<double> reference = infinite_order_solution(c);
  measure_floor(s, c, reference, disk, cfg.disk_radius);
  for (int order : cfg.orders) s.rows.push_back(order_row(c, reference, order, cfg.disk_radius));
  fit_orders(s, cfg);
  return s;
}

}  // namespace

BoundaryStudy run_boundary_study(const BoundaryConfig& cfg,
                                 const std::function<void(const BoundarySeries&)>& progress) {
  cfg.validate();
  const auto t0 = Clock::now();
  const auto disk = make_disk(cfg.disk);
  if (!disk->has_potential()) throw InputError("disk '" + cfg.disk + "' has no exact potential to measure against");
  BoundaryStudy study{cfg, cfg.disk_radius / cfg.cells_per_radius, disk->description(), {}, 0};
  const int threads = Fftw::resolve_threads(cfg.threads);
  for (double ratio : cfg.ratios) {
    BoundarySeries s = boundary_series(cfg, *disk, study.hr, threads, ratio);
    if (progress) progress(s);
    study.series.push_back(std::move(s));
  }
  study.seconds = seconds_since(t0);
  return study;
}

nlohmann::json to_json(const BoundaryStudy& s) {
  nlohmann::json series = nlohmann::json::array();
  for (const BoundarySeries& b : s.series) {
    nlohmann::json rows = nlohmann::json::array();
    for (const BoundaryRow& r : b.rows)
      rows.push_back({{"order", r.order},
                      {"boundary", plane_error_json(r.boundary)},
                      {"error", plane_error_json(r.error)},
                      {"error_l2_cylinder", number(r.error_l2_cylinder)},
                      {"value_error", number(r.value_error)}});
    series.push_back({{"ratio", b.ratio},
                      {"radius", b.radius},
                      {"nr", b.nr},
                      {"nz", b.nz},
                      {"mass_radius", b.mass_radius},
                      {"floor", plane_error_json(b.floor)},
                      {"floor_l2_cylinder", number(b.floor_l2_cylinder)},
                      {"boundary_value_error", number(b.boundary_value_error)},
                      {"fit_slope", number(b.fit_slope)},
                      {"fit_factor", number(b.fit_factor)},
                      {"expected_factor", b.expected_factor},
                      {"disk_factor", b.disk_factor},
                      {"fit_points", b.fit_points},
                      {"value_fit_slope", number(b.value_fit_slope)},
                      {"value_fit_factor", number(b.value_fit_factor)},
                      {"rows", rows}});
  }
  const BoundaryConfig& c = s.config;
  return {{"study", "boundary"},
          {"grid",
           {{"hr", s.hr},
            {"nphi", c.nphi},
            {"hz", s.hr},
            {"cells_per_radius", c.cells_per_radius},
            {"disk_radius", c.disk_radius}}},
          {"disk", c.disk},
          {"disk_description", s.disk_description},
          {"config",
           {{"ratios", c.ratios},
            {"orders", c.orders},
            {"threads", c.threads},
            {"planner", std::string(planner_name(c.planner))},
            {"method", "direct"},
            {"fit_floor", c.fit_floor}}},
          {"seconds", s.seconds},
          {"series", series}};
}

}  // namespace diskgrav
