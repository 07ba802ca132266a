// The `diskgrav stability` studies as library functions (docs/stability.md): omega scans per harmonic,
// warm starts against cold starts and the Cartesian convolution, and the multipole boundary's error.
#include "diskgrav/stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "diskgrav/accuracy.hpp"
#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/multipole_boundary.hpp"

namespace diskgrav {

namespace {

constexpr double pi = std::numbers::pi;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void require_at_least(const char* what, long value, long least) {
  if (value < least) throw InputError(fmt::format("{} = {} must be at least {}", what, value, least));
}

void require_positive(const char* what, double value) {
  if (!(std::isfinite(value) && value > 0))
    throw InputError(fmt::format("{} = {} must be positive and finite", what, value));
}

std::vector<double> copy_of(std::span<const double> s) { return {s.begin(), s.end()}; }

// ---- Densities of the warm-start study: the `clumps` disk turned, and with clumps added ----

struct Clump {
  double x, y, s, sigma0;
};

// The clump that grows by 10 % (grow-clump) and the six that appear (new-clumps): inside the rim of
// `clumps` (r <= 0.8), widths 0.03 - 0.06 (1 - 2 cells of hr = 1/32), amplitudes like its own clumps.
constexpr Clump growing_clump{-0.55, -0.30, 0.05, 3.0};
constexpr double growth = 1.10;
constexpr Clump new_clumps[] = {{0.70, 0.10, 0.04, 3.0},   {-0.60, 0.05, 0.05, 2.5}, {0.00, 0.80, 0.03, 4.0},
                                {-0.35, -0.65, 0.05, 2.0}, {0.25, 0.55, 0.04, 3.0},  {0.55, -0.40, 0.06, 2.0}};

// Distance from the point (x, y) to the annular sector ra <= r <= rb, pa <= phi <= pb (pb - pa <= pi):
// inside the sector's angles the nearest point has the point's own angle; outside them it lies on one
// of the two radial edges.
double distance_to_sector(double x, double y, double ra, double rb, double pa, double pb) {
  const double r = std::hypot(x, y);
  double a = std::atan2(y, x) - pa;
  a -= 2 * pi * std::floor(a / (2 * pi));
  if (a <= pb - pa) return std::max({0.0, ra - r, r - rb});
  double d = INFINITY;
  for (double p : {pa, pb}) {
    const double ex = std::cos(p), ey = std::sin(p);
    const double t = std::clamp(x * ex + y * ey, ra, rb);
    d = std::min(d, std::hypot(x - t * ex, y - t * ey));
  }
  return d;
}

// A Gaussian clump sigma0 exp(-d^2 / (2 s^2)) about (x, y): the named `gaussian` disk moved and
// rescaled. Its Phi is sigma0 s f(d / s), so Phi_c(p) = (sigma0 / sigma_g)(s / s_g) Phi_g((p - c) s_g / s)
// and g_c(p) = (sigma0 / sigma_g) g_g((p - c) s_g / s), with sigma_g = sigma(0) and s_g from the mass
// 2 pi s_g^2 sigma_g of the named disk. Cell and sector averages: the base class's adaptive cubature,
// skipped beyond 10 s (exp(-50) ~ 2e-22 of the peak).
class GaussianClump final : public AnalyticDisk {
 public:
  GaussianClump(const AnalyticDisk& unit, Clump c)
      : unit_(unit), c_(c), sigma_u_(unit.sigma(0, 0)), s_u_(std::sqrt(unit.mass() / (2 * pi * sigma_u_))) {}

  std::string name() const override { return "clump"; }
  double sigma(double x, double y) const override {
    const double dx = x - c_.x, dy = y - c_.y;
    return c_.sigma0 * std::exp(-(dx * dx + dy * dy) / (2 * c_.s * c_.s));
  }
  double phi(double x, double y) const override {
    const double k = s_u_ / c_.s;
    return c_.sigma0 / sigma_u_ / k * unit_.phi((x - c_.x) * k, (y - c_.y) * k);
  }
  Vec2 accel(double x, double y) const override {
    const double k = s_u_ / c_.s, a = c_.sigma0 / sigma_u_;
    const Vec2 g = unit_.accel((x - c_.x) * k, (y - c_.y) * k);
    return {a * g.x, a * g.y};
  }
  double mass() const override { return 2 * pi * c_.s * c_.s * c_.sigma0; }
  double support_radius() const override { return INFINITY; }
  double extent() const override { return unit_.extent(); }
  double mass_outside_extent() const override { return 0; }
  bool smooth() const override { return true; }
  std::string description() const override {
    return fmt::format("gaussian clump (x,y,s,sigma0) = ({},{},{},{})", c_.x, c_.y, c_.s, c_.sigma0);
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    const double dx = std::max({0.0, xa - c_.x, c_.x - xb}), dy = std::max({0.0, ya - c_.y, c_.y - yb});
    return std::hypot(dx, dy) > 10 * c_.s ? 0.0 : AnalyticDisk::cell_average(xa, xb, ya, yb);
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    return distance_to_sector(c_.x, c_.y, ra, rb, pa, pb) > 10 * c_.s ? 0.0
                                                                      : AnalyticDisk::sector_average(ra, rb, pa, pb);
  }

 private:
  const AnalyticDisk& unit_;
  Clump c_;
  double sigma_u_, s_u_;
};

// A base disk turned by `rotation` (counter-clockwise; analytic_disk.hpp's rotated_disk) plus clumps:
// what the density becomes between two solves.
class ChangedDisk final : public AnalyticDisk {
 public:
  ChangedDisk(std::string name, const AnalyticDisk& base, double rotation, const AnalyticDisk& unit,
              std::span<const Clump> clumps)
      : name_(std::move(name)), turned_(rotated_disk(base, rotation)), rot_(rotation) {
    for (const Clump& c : clumps) clumps_.push_back(std::make_unique<GaussianClump>(unit, c));
  }

  std::string name() const override { return name_; }
  double sigma(double x, double y) const override {
    double v = turned_->sigma(x, y);
    for (const auto& c : clumps_) v += c->sigma(x, y);
    return v;
  }
  double phi(double x, double y) const override {
    double v = turned_->phi(x, y);
    for (const auto& c : clumps_) v += c->phi(x, y);
    return v;
  }
  Vec2 accel(double x, double y) const override {
    Vec2 g = turned_->accel(x, y);
    for (const auto& c : clumps_) {
      const Vec2 k = c->accel(x, y);
      g.x += k.x;
      g.y += k.y;
    }
    return g;
  }
  double mass() const override {
    double m = turned_->mass();
    for (const auto& c : clumps_) m += c->mass();
    return m;
  }
  double support_radius() const override { return INFINITY; }
  double extent() const override { return turned_->extent(); }
  double mass_outside_extent() const override { return turned_->mass_outside_extent(); }
  bool smooth() const override { return false; }
  std::string description() const override {
    std::string d = turned_->description();
    for (const auto& c : clumps_) d += " + " + c->description();
    return d;
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    // A turned base has no exact rectangle average of its own: adaptive cubature of the whole sigma.
    if (rot_ != 0) return AnalyticDisk::cell_average(xa, xb, ya, yb);
    double v = turned_->cell_average(xa, xb, ya, yb);
    for (const auto& c : clumps_) v += c->cell_average(xa, xb, ya, yb);
    return v;
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    double v = turned_->sector_average(ra, rb, pa, pb);
    for (const auto& c : clumps_) v += c->sector_average(ra, rb, pa, pb);
    return v;
  }

 private:
  std::string name_;
  std::unique_ptr<AnalyticDisk> turned_;
  double rot_;
  std::vector<std::unique_ptr<GaussianClump>> clumps_;
};

// The density before and after the change of one warm-start case.
struct Change {
  std::string description;
  std::unique_ptr<ChangedDisk> before, after;
};

Change make_change(const std::string& name, const AnalyticDisk& clumps, const AnalyticDisk& unit,
                   const CylindricalGrid& g) {
  const std::span<const Clump> none;
  Change c;
  if (name == "rotate-cell" || name == "rotate-0.01") {
    const double turn = name == "rotate-cell" ? g.hphi() : 0.01;
    c.description = fmt::format("clumps turned by {:.6g} rad = {:.3g} x hphi", turn, turn / g.hphi());
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, none);
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, turn, unit, none);
  } else if (name == "grow-clump") {
    Clump grown = growing_clump;
    grown.sigma0 *= growth;
    c.description = fmt::format("clumps + a clump (x,y,s) = ({},{},{}) whose amplitude grows from {} to {:.3g}",
                                grown.x, grown.y, grown.s, growing_clump.sigma0, grown.sigma0);
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, std::span(&growing_clump, 1));
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, 0.0, unit, std::span(&grown, 1));
  } else if (name == "new-clumps") {
    c.description = fmt::format("clumps + {} new clumps (s = 0.03 - 0.06, sigma0 = 2 - 4)", std::size(new_clumps));
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, none);
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, 0.0, unit, std::span(new_clumps));
  } else {
    std::string known;
    for (const auto& n : warm_start_case_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown warm-start case '" + name + "' (known: " + known + ")");
  }
  return c;
}

// ---- The direct-sum boundary: the multipole expansion's infinite-order limit on the same grid ----

// Phi(x) = -sum_c q_c / |x - w_c| over the cell masses q_c = sigma_c A_c at the cell centres w_c, the
// masses the multipole moments are built from, at every Dirichlet point of the cylinder. Source and
// boundary points share the angles phi_k, so the kernel depends on k - k' only: per (boundary level,
// source ring) one row of nphi kernel values, then a cyclic sum, O(nphi^2 nr (nz + nr)) in all.
class DirectSumBoundary {
 public:
  DirectSumBoundary(const CylinderDomain& d, std::span<const double> sigma, int threads)
      : d_(d), side_(static_cast<std::size_t>(d.plane.nphi) * d.nz), top_(d.plane.cells()) {
    const CylindricalGrid& g = d.plane;
    const int nr = g.nr, nphi = g.nphi, nz = d.nz;
    // One boundary row: value at (rb, phi_k, z) for all k, into out[k * stride].
    auto row = [&](double rb, double z, double* out, std::size_t stride, std::vector<double>& kern) {
      for (int k = 0; k < nphi; ++k) out[k * stride] = 0;
      for (int i = 0; i < nr; ++i) {
        const double ri = g.rc(i), area = g.cell_area(i);
        for (int dk = 0; dk < nphi; ++dk)
          kern[dk] = area / std::sqrt(rb * rb + ri * ri - 2 * rb * ri * std::cos(dk * g.hphi()) + z * z);
        const double* s = sigma.data() + i;
        for (int k = 0; k < nphi; ++k) {
          double sum = 0;
          for (int kp = 0; kp < nphi; ++kp) sum += s[static_cast<std::size_t>(kp) * nr] * kern[(k - kp + nphi) % nphi];
          out[k * stride] -= sum;
        }
      }
    };
#pragma omp parallel num_threads(threads)
    {
      std::vector<double> kern(nphi);
#pragma omp for schedule(dynamic, 1)
      for (int n = 0; n < nz + nr; ++n) {
        if (n < nz)
          row(g.radius(), d.zc(n), side_.data() + n, nz, kern);
        else
          row(g.rc(n - nz), d.zmax(), top_.data() + (n - nz), nr, kern);
      }
    }
  }

  // The value at a Dirichlet point, as fill_boundary asks for them: (R, phi_k, z_j) or (r_i, phi_k, zmax).
  double operator()(double r, double phi, double z) const {
    const CylindricalGrid& g = d_.plane;
    const long k = std::lround(phi / g.hphi() - 0.5);
    const bool top = z > d_.zmax() - 0.25 * d_.hz;
    const long n = top ? std::lround(r / g.hr - 0.5) : std::lround(z / d_.hz - 0.5);
    const bool on_grid = k >= 0 && k < g.nphi && std::abs(g.phic(static_cast<int>(k)) - phi) < 1e-9 &&
                         (top ? n >= 0 && n < g.nr && std::abs(g.rc(static_cast<int>(n)) - r) < 1e-9 * g.radius()
                              : n >= 0 && n < d_.nz && std::abs(r - g.radius()) < 1e-9 * g.radius());
    if (!on_grid) throw std::logic_error("direct-sum boundary asked for a point that is not a boundary node");
    return top ? top_[static_cast<std::size_t>(k) * g.nr + n] : side_[static_cast<std::size_t>(k) * d_.nz + n];
  }
  // Layouts of fill_boundary: side[k*nz + j], top[k*nr + i].
  std::span<const double> side() const { return side_; }
  std::span<const double> top() const { return top_; }

 private:
  CylinderDomain d_;
  std::vector<double> side_, top_;
};

// The same sum at one arbitrary point (for checking the direct-sum boundary against an exact potential).
double direct_sum_at(const CylindricalGrid& g, std::span<const double> sigma, double x, double y, double z) {
  double p = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const double dx = x - g.rc(i) * std::cos(g.phic(k)), dy = y - g.rc(i) * std::sin(g.phic(k));
      p -= sigma[static_cast<std::size_t>(k) * g.nr + i] * g.cell_area(i) / std::sqrt(dx * dx + dy * dy + z * z);
    }
  return p;
}

// Max |multipole - direct sum| / max |direct sum| over the side and top faces: the expansion's
// truncation error where it is applied.
double boundary_value_error(const CylinderDomain& d, std::span<const double> sigma, int order,
                            const DirectSumBoundary& exact) {
  MultipoleExpansion e(order);
  e.compute(d, sigma);
  std::vector<double> side(exact.side().size()), top(exact.top().size());
  e.evaluate_boundary(d, side, top);
  double dmax = 0, vmax = 0;
  for (auto [a, b] :
       {std::pair{std::span<const double>(side), exact.side()}, {std::span<const double>(top), exact.top()}})
    for (std::size_t n = 0; n < a.size(); ++n) {
      dmax = std::max(dmax, std::abs(a[n] - b[n]));
      vmax = std::max(vmax, std::abs(b[n]));
    }
  return dmax / vmax;
}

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

// NaN (no value) as JSON null, so that no output file holds a NaN.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json domain_json(const CylinderDomain& d) {
  return {{"nr", d.plane.nr}, {"nphi", d.plane.nphi},       {"nz", d.nz},       {"hr", d.plane.hr},
          {"hz", d.hz},       {"radius", d.plane.radius()}, {"zmax", d.zmax()}, {"harmonics", d.plane.nphi / 2 + 1}};
}

nlohmann::json cylinder_json(const StudyCylinder& c) {
  return {{"nr", c.nr},
          {"nphi", c.nphi},
          {"radius", c.radius},
          {"threads", c.threads},
          {"planner", std::string(planner_name(c.planner))}};
}

nlohmann::json to_json(const PlaneError& e) { return {{"l2", number(e.l2)}, {"max", number(e.max)}}; }

}  // namespace

// ---- Shared pieces ----

CylindricalOptions StudyCylinder::options() const {
  CylindricalOptions o;
  o.threads = threads;
  o.planner = planner;
  return o;
}

void StudyCylinder::validate() const {
  require_at_least("nr", nr, 4);
  require_at_least("nphi", nphi, 4);
  require_positive("radius", radius);
  require_at_least("threads", threads, 0);
}

PlaneError plane_error(const CylindricalGrid& g, std::span<const double> a, std::span<const double> b, double r_limit) {
  if (a.size() != g.cells() || b.size() != g.cells()) throw std::invalid_argument("plane_error: wrong field length");
  double e2 = 0, v2 = 0, emax = 0, vmax = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr && g.rc(i) < r_limit; ++i) {
      const std::size_t c = static_cast<std::size_t>(k) * g.nr + i;
      const double d = a[c] - b[c];
      e2 += g.cell_area(i) * d * d;
      v2 += g.cell_area(i) * b[c] * b[c];
      emax = std::max(emax, std::abs(d));
      vmax = std::max(vmax, std::abs(b[c]));
    }
  return {std::sqrt(e2 / v2), emax / vmax};
}

std::vector<double> exact_on_plane(const AnalyticDisk& disk, const CylindricalGrid& g) {
  std::vector<double> phi(g.cells());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      phi[static_cast<std::size_t>(k) * g.nr + i] =
          disk.phi(g.rc(i) * std::cos(g.phic(k)), g.rc(i) * std::sin(g.phic(k)));
  return phi;
}

// ---- omega ----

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

OmegaStudy run_omega_study(const OmegaConfig& cfg, const std::function<void(const OmegaSeries&)>& progress) {
  cfg.validate();
  const auto t0 = Clock::now();
  const auto disk = make_disk(cfg.disk);
  CylindricalOptions o = cfg.cylinder.options();
  o.control.start = StartMode::cold;  // every count from zero, so that counts at different omegas compare
  o.control.tol = cfg.tol;
  o.control.max_iter = cfg.max_iter;
  CylindricalSolver solver(cfg.cylinder.grid(), o);
  solver.load_profile(*disk);

  OmegaStudy study{cfg, solver.domain(), disk->description(), {}, 0};
  for (int m : cfg.harmonics) {
    // Sweeps at one omega; a SolveError past the cap marks an omega that does not converge in time.
    auto run = [&](double w) {
      solver.set_omega(m, w);
      bool converged = true;
      try {
        solver.solve_harmonic(m);
      } catch (const SolveError&) {
        converged = false;
      }
      const HarmonicStatus& st = solver.harmonic_status(m);
      return OmegaPoint{w, st.iterations, st.residual, converged};
    };
    OmegaSeries s;
    s.m = m;
    // The solver stops harmonic m at its share of the global residual <= tol / sqrt(harmonics), so a
    // harmonic that carries little of the sources would stop after a sweep or two, in the transient of
    // SOR rather than at its asymptotic rate. Each scan instead asks for the same reduction, cfg.tol, of
    // the harmonic's own cold-start residual (measured by a solve with an infinite tolerance: 0 sweeps).
    SolveControl control = solver.control();
    control.tol = std::numeric_limits<double>::max();
    solver.set_control(control);
    s.initial_residual = solver.solve_harmonic(m).residual;
    if (!(s.initial_residual > 0))
      throw InputError(fmt::format("harmonic m = {} carries no source on disk '{}': nothing to iterate", m, cfg.disk));
    control.tol = cfg.tol * s.initial_residual * std::sqrt(static_cast<double>(solver.harmonic_count()));
    solver.set_control(control);
    s.jacobi_radius = solver.jacobi_radius(m);
    s.default_omega = solver.optimal_omega(m);
    const OmegaPoint at_default = run(s.default_omega);
    s.default_iterations = at_default.iterations;

    std::map<long, OmegaPoint> scanned;  // keyed by omega in units of 1e-9, so no omega runs twice
    auto visit = [&](double w) {
      const long key = std::lround(w * 1e9);
      if (w > 0 && w < 2 && !scanned.count(key)) scanned.emplace(key, run(w));
    };
    // The optimal plateau of the points so far: the fewest sweeps among converged omegas.
    auto plateau = [&] {
      s.best_iterations = cfg.max_iter + 1;
      for (const auto& [key, p] : scanned) {
        if (!p.converged) continue;
        if (p.iterations < s.best_iterations) {
          s.best_iterations = p.iterations;
          s.best_omega = s.best_omega_end = p.omega;
        } else if (p.iterations == s.best_iterations) {
          s.best_omega_end = p.omega;
        }
      }
    };
    for (double w : cfg.omegas.empty() ? default_omega_scan() : cfg.omegas) visit(w);
    plateau();
    // Refine around the coarse plateau, which the scan's step can miss by up to a step, and around the
    // default, so that the chart shows both on the fine scale. The fine points are multiples of the
    // step, independent of the default (which is never scanned itself).
    if (cfg.refine_step > 0) {
      const double step = cfg.refine_step, margin = cfg.refine_steps * step;
      auto refine = [&](double lo, double hi) {
        for (long n = std::lround(std::ceil(lo / step)); n * step <= hi + 1e-12; ++n) visit(n * step);
      };
      if (s.best_iterations <= cfg.max_iter) refine(s.best_omega - margin, s.best_omega_end + margin);
      refine(s.default_omega - margin, s.default_omega + margin);
      plateau();
    }
    if (s.best_iterations > cfg.max_iter)
      s.best_omega = s.best_omega_end = std::numeric_limits<double>::quiet_NaN();  // nothing converged
    s.distance = std::max({0.0, s.best_omega - s.default_omega, s.default_omega - s.best_omega_end});
    for (const auto& [key, p] : scanned) s.points.push_back(p);
    solver.set_omega(m, s.default_omega);
    if (progress) progress(s);
    study.series.push_back(std::move(s));
  }
  study.seconds = seconds_since(t0);
  return study;
}

// ---- warm-start ----

void prime_warm_start(CylindricalSolver& solver, std::span<const double> before, std::span<const double> after) {
  SolveControl c = solver.control();
  c.method = SolveMethod::direct;
  c.start = StartMode::warm;
  c.budget = 0;
  solver.set_control(c);
  solver.load_grid(before);
  solver.solve();
  solver.load_grid(after);
}

const SolveReport& solve_sor_warm(CylindricalSolver& solver, double tol, long budget, long max_iter) {
  solver.set_control({SolveMethod::sor, StartMode::warm, tol, max_iter, budget});
  return solver.solve();
}

std::vector<std::string> warm_start_case_names() { return {"rotate-cell", "rotate-0.01", "grow-clump", "new-clumps"}; }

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

namespace {

// One SOR solver taken through a case's change from a chosen start, measured against the direct answer.
class WarmStartRun {
 public:
  WarmStartRun(const WarmStartConfig& cfg, const CylindricalGrid& g, std::vector<double> before,
               std::vector<double> after, std::vector<double> reference, double floor)
      : cfg_(cfg),
        solver_(g, options(cfg)),
        before_(std::move(before)),
        after_(std::move(after)),
        reference_(std::move(reference)),
        floor_(floor) {}

  static CylindricalOptions options(const WarmStartConfig& cfg) {
    CylindricalOptions o = cfg.cylinder.options();
    o.multipole_order = cfg.multipole_order;
    o.control.max_iter = cfg.max_iter;
    return o;
  }

  // Warm: the old density solved exactly (the converged state of the previous time step), then the new
  // density loaded; cold: the state forgotten. Either way the next SOR solve starts "warm" from it.
  void prime(StartMode start) {
    if (start == StartMode::warm) {
      prime_warm_start(solver_, before_, after_);
    } else {
      solver_.reset_solution();
      solver_.load_grid(after_);
    }
  }
  const SolveReport& sor(double tol, long budget) { return solve_sor_warm(solver_, tol, budget, cfg_.max_iter); }
  double error() const { return plane_error(solver_.grid(), solver_.phi(), reference_).l2; }

  StartResult run(StartMode start, std::vector<double>& sweep_seconds) {
    StartResult r;
    r.start = std::string(start_mode_name(start));
    for (long b : cfg_.budgets) {
      prime(start);
      const SolveReport& rep = sor(1e-8, b);
      r.budgets.push_back({b, error(), rep.residual, rep.seconds});
    }
    // Error after each further sweep: budget-1 solves in a row continue the same stationary iteration.
    // The curve runs past the largest budget and stops a decade below the floor or at curve_sweeps.
    prime(start);
    const long longest = *std::max_element(cfg_.budgets.begin(), cfg_.budgets.end());
    for (long n = 1; n <= cfg_.curve_sweeps; ++n) {
      sweep_seconds.push_back(sor(1e-8, 1).phase_seconds("harmonics"));
      r.curve.push_back(error());
      if (r.budget_to_floor < 0 && r.curve.back() <= floor_) r.budget_to_floor = n;
      if (n >= longest && r.curve.back() <= 0.1 * floor_) break;
    }
    // The largest tolerance on the ladder (4 per decade) whose solve reaches the floor.
    const int steps = static_cast<int>(std::ceil(4 * std::log10(cfg_.max_tol / cfg_.min_tol) - 1e-9));
    for (int n = 0; n <= steps; ++n) {
      const double tol = cfg_.max_tol * std::pow(10.0, -0.25 * n);
      prime(start);
      try {
        r.to_floor = tolerance_run(tol);
      } catch (const SolveError&) {
        continue;  // past max_iter at this tolerance: try the next
      }
      if (r.to_floor.reached) break;
    }
    prime(start);
    r.default_tol = tolerance_run(1e-8);
    return r;
  }

 private:
  ToleranceRun tolerance_run(double tol) {
    const SolveReport& rep = sor(tol, 0);
    ToleranceRun t;
    t.tol = tol;
    t.total_sweeps = rep.iterations;
    for (int m = 0; m < solver_.harmonic_count(); ++m)
      t.max_sweeps = std::max(t.max_sweeps, solver_.harmonic_status(m).iterations);
    t.m0_sweeps = solver_.harmonic_status(0).iterations;
    t.error = error();
    t.residual = rep.residual;
    t.seconds = rep.seconds;
    t.harmonic_seconds = rep.phase_seconds("harmonics");
    t.reached = t.error <= floor_;
    return t;
  }

  const WarmStartConfig& cfg_;
  CylindricalSolver solver_;
  std::vector<double> before_, after_, reference_;
  double floor_;
};

// The exact answer on a Cartesian grid for a point-sampled kernel: accuracy.hpp's Reference without
// the cell averages, which reference_on() would integrate adaptively for every cell (seconds per
// case for a turned disk, whose rim has no closed-form rectangle average).
Reference point_reference(const AnalyticDisk& disk, const CartesianGrid& g) {
  Reference ref;
  ref.phi.resize(g.cells());
  ref.g.resize(g.cells());
  ref.in_disk.resize(g.cells());
  ref.sigma_point.resize(g.cells());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      ref.phi[c] = disk.phi(g.xc(i), g.yc(j));
      ref.g[c] = disk.accel(g.xc(i), g.yc(j));
      ref.sigma_point[c] = disk.sigma(g.xc(i), g.yc(j));
      ref.in_disk[c] = ref.sigma_point[c] > 0;
    }
  return ref;
}

// The Cartesian convolution on the matched grid: h = hr, the square [-R, R]^2 that covers the cylinder,
// with the default (lattice, point-sampled) kernel. Its cost is one FFT pair whatever the density or
// the previous solve.
CartesianTiming time_cartesian(const AnalyticDisk& disk, const StudyCylinder& cyl, int repeats) {
  CartesianTiming t;
  t.n = 2 * cyl.nr;
  const CartesianGrid grid = CartesianGrid::square(t.n, cyl.radius);
  t.h = grid.hx;
  CartesianSolver solver(grid, {KernelSpec{}, AccelMethod::finite_difference, cyl.threads, cyl.planner});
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
  CylindricalSolver direct(g, o);  // the converged answers: the same equations solved exactly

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

// ---- boundary ----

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

BoundaryStudy run_boundary_study(const BoundaryConfig& cfg,
                                 const std::function<void(const BoundarySeries&)>& progress) {
  cfg.validate();
  const auto t0 = Clock::now();
  const auto disk = make_disk(cfg.disk);
  if (!disk->has_potential()) throw InputError("disk '" + cfg.disk + "' has no exact potential to measure against");
  BoundaryStudy study{cfg, cfg.disk_radius / cfg.cells_per_radius, disk->description(), {}, 0};
  const int threads = Fftw::resolve_threads(cfg.threads);
  for (double ratio : cfg.ratios) {
    const int nr = static_cast<int>(std::lround(ratio * cfg.cells_per_radius));
    const CylindricalGrid g{nr, cfg.nphi, study.hr};
    CylindricalOptions o;
    o.threads = cfg.threads;
    o.planner = cfg.planner;
    o.control.method = SolveMethod::direct;  // no iteration error: what is left is boundary + interior
    const CylinderDomain domain = CylindricalSolver::resolve_domain(g, o);
    BoundarySeries s;
    s.radius = g.radius();
    s.ratio = s.radius / cfg.disk_radius;
    s.nr = nr;
    s.nz = domain.nz;

    // The infinite-order reference: the direct sum over the same cell masses as the boundary.
    auto sigma = std::make_shared<std::vector<double>>();
    {
      CylindricalSolver sampler(g, o);
      sampler.load_profile(*disk);
      *sigma = copy_of(sampler.density());
    }
    const std::vector<double> exact = exact_on_plane(*disk, g);
    auto direct_sum = std::make_shared<DirectSumBoundary>(domain, *sigma, threads);
    o.exact_boundary = [direct_sum](double r, double phi, double z) { return (*direct_sum)(r, phi, z); };
    CylindricalSolver infinite(g, o);
    infinite.load_grid(*sigma);
    infinite.solve();
    const std::vector<double> reference = copy_of(infinite.phi());
    s.floor = plane_error(g, reference, exact, cfg.disk_radius);
    s.floor_l2_cylinder = plane_error(g, reference, exact).l2;
    double dmax = 0, vmax = 0;
    for (int k = 0; k < g.nphi; ++k) {
      const double x = s.radius * std::cos(g.phic(k)), y = s.radius * std::sin(g.phic(k)), v = disk->phi(x, y);
      dmax = std::max(dmax, std::abs(direct_sum_at(g, *sigma, x, y, 0) - v));
      vmax = std::max(vmax, std::abs(v));
    }
    s.boundary_value_error = dmax / vmax;
    MultipoleExpansion moments(0);
    moments.compute(g, *sigma);
    s.mass_radius = moments.mass_radius();

    o.exact_boundary = nullptr;
    std::vector<double> fit_x, fit_y, value_x, value_y;
    for (int order : cfg.orders) {
      o.multipole_order = order;
      CylindricalSolver solver(g, o);
      solver.load_grid(*sigma);
      solver.solve();
      BoundaryRow row;
      row.order = order;
      row.boundary = plane_error(g, solver.phi(), reference, cfg.disk_radius);
      row.error = plane_error(g, solver.phi(), exact, cfg.disk_radius);
      row.error_l2_cylinder = plane_error(g, solver.phi(), exact).l2;
      row.value_error = boundary_value_error(domain, *sigma, order, *direct_sum);
      // Order 1 adds nothing about the centre of mass (the dipole vanishes): the fits start at 2.
      if (order >= 2 && row.boundary.l2 > cfg.fit_floor) {
        fit_x.push_back(order);
        fit_y.push_back(std::log10(row.boundary.l2));
      }
      if (order >= 2 && row.value_error > cfg.fit_floor) {
        value_x.push_back(order);
        value_y.push_back(std::log10(row.value_error));
      }
      s.rows.push_back(row);
    }
    constexpr double none = std::numeric_limits<double>::quiet_NaN();
    s.fit_points = static_cast<int>(fit_x.size());
    s.fit_slope = fit_x.size() >= 2 ? slope(fit_x, fit_y) : none;
    s.fit_factor = std::pow(10.0, s.fit_slope);
    s.value_fit_slope = value_x.size() >= 2 ? slope(value_x, value_y) : none;
    s.value_fit_factor = std::pow(10.0, s.value_fit_slope);
    s.expected_factor = s.mass_radius / s.radius;
    s.disk_factor = cfg.disk_radius / s.radius;
    if (progress) progress(s);
    study.series.push_back(std::move(s));
  }
  study.seconds = seconds_since(t0);
  return study;
}

// ---- JSON ----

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
           {{"cylinder", cylinder_json(c.cylinder)},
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
           {{"cylinder", cylinder_json(c.cylinder)},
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

nlohmann::json to_json(const BoundaryStudy& s) {
  nlohmann::json series = nlohmann::json::array();
  for (const BoundarySeries& b : s.series) {
    nlohmann::json rows = nlohmann::json::array();
    for (const BoundaryRow& r : b.rows)
      rows.push_back({{"order", r.order},
                      {"boundary", to_json(r.boundary)},
                      {"error", to_json(r.error)},
                      {"error_l2_cylinder", number(r.error_l2_cylinder)},
                      {"value_error", number(r.value_error)}});
    series.push_back({{"ratio", b.ratio},
                      {"radius", b.radius},
                      {"nr", b.nr},
                      {"nz", b.nz},
                      {"mass_radius", b.mass_radius},
                      {"floor", to_json(b.floor)},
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
