// Cylindrical backend: angular FFT + per-harmonic (r, z) Laplace problems by block SOR or directly
// (docs/method.md §2.1; the derivation and measured numbers are in docs/cylindrical-solver.md). The
// solver as its steps; each harmonic's line equations are in harmonic_lines.hpp, their direct solve in
// direct_harmonic_solve.hpp, the over-relaxation in omega_estimate.hpp, the per-harmonic interface of the
// studies in cylindrical_harmonics.cpp, and loading and read-back in cylindrical_load_readback.cpp.
#include "diskgrav/cylindrical_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "cylindrical_differences.hpp"
#include "cylindrical_harmonic.hpp"
#include "direct_harmonic_solve.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"
#include "harmonic_lines.hpp"
#include "omega_estimate.hpp"

namespace diskgrav {

namespace {
constexpr double pi = std::numbers::pi;
}  // namespace

std::string_view solve_method_name(SolveMethod m) { return m == SolveMethod::sor ? "sor" : "direct"; }

std::string_view start_mode_name(StartMode s) {
  switch (s) {
    case StartMode::warm: return "warm";
    case StartMode::cold: return "cold";
    case StartMode::boundary: return "boundary";
  }
  return "?";
}

void SolveControl::validate() const {
  if (!(tol > 0 && std::isfinite(tol))) throw InputError("tolerance " + format_number(tol) + " must be positive");
  if (max_iter < 1) throw InputError("max_iter " + std::to_string(max_iter) + " must be at least 1");
  if (budget < 0) throw InputError("budget " + std::to_string(budget) + " must not be negative");
}

CylinderDomain CylindricalSolver::resolve_domain(const CylindricalGrid& grid, const CylindricalOptions& o) {
  grid.validate();
  if (o.nz < 0 || !(o.zmax >= 0 && std::isfinite(o.zmax)) || !(o.hz >= 0 && std::isfinite(o.hz)))
    throw InputError("nz, zmax and hz must be non-negative and finite (0: default)");
  CylinderDomain d{grid, 0, 0};
  d.hz = o.hz > 0 ? o.hz : (o.nz > 0 && o.zmax > 0 ? o.zmax / o.nz : grid.hr);
  const double zmax = o.zmax > 0 ? o.zmax : grid.radius();
  // nz even: the direct method's DCT-IV runs as an nz/2-point FFT.
  d.nz = o.nz > 0 ? o.nz : 2 * static_cast<int>(std::lround(zmax / (2 * d.hz)));
  if (o.nz > 0 && o.zmax > 0 && o.hz > 0 && std::abs(o.nz * o.hz - o.zmax) > 1e-9 * o.zmax)
    throw InputError("nz * hz = " + format_number(o.nz * o.hz) + " differs from zmax = " + format_number(o.zmax));
  if (d.nz < 4 || d.nz % 2 != 0)
    throw InputError("the cylinder needs an even number of at least 4 cells in z, got nz = " + std::to_string(d.nz));
  return d;
}

std::size_t CylindricalSolver::memory_bytes(const CylindricalGrid& grid, const CylindricalOptions& o) {
  const CylinderDomain d = resolve_domain(grid, o);
  const std::size_t nr = grid.nr, nphi = grid.nphi, nz = d.nz, nharm = nphi / 2 + 1;
  const std::size_t threads = Fftw::resolve_threads(o.threads);
  // Each process of a distributed run holds the solutions of at most ceil(harmonics / parts).
  const std::size_t parts = o.exchange ? static_cast<std::size_t>(std::max(1, o.exchange->parts())) : 1;
  const std::size_t owned = (nharm + parts - 1) / parts;
  const std::size_t per_harmonic = 10 * nr;
  const std::size_t spectra = nharm * (6 * nr + 2 * nz) + owned * 2 * nr * nz;
  const std::size_t planes = nphi * (6 * nr + nz);
  const std::size_t per_thread = 4 * nr * nz + 7 * nr;
  return (nharm * per_harmonic + spectra + planes + threads * per_thread + 7 * nr + 2 * nz) * sizeof(double);
}

// Plans and factorises once: every later solve only executes (docs/design.md "Performance conventions").
CylindricalSolver::CylindricalSolver(const CylindricalGrid& grid, const CylindricalOptions& options)
    : domain_(resolve_domain(grid, options)), options_(options), control_(options.control) {
  auto t = PhaseClock::now();
  validate_options();
  multipole_ = std::make_unique<MultipoleExpansion>(options_.multipole_order);
  require_memory(memory_bytes(grid, options_), "cylindrical grid " + std::to_string(grid.nr) + " x " +
                                                   std::to_string(grid.nphi) + " x " + std::to_string(domain_.nz));
  threads_ = Fftw::resolve_threads(options_.threads);
  nharm_ = grid.nphi / 2 + 1;
  coefficients_ = std::make_unique<const LineCoefficients>(domain_);
  allocate_fields();
  build_harmonics();
  assign_owners();
  allocate_scratch();
  plan_transforms();
  setup_seconds_ = lap_seconds(t);
}

void CylindricalSolver::validate_options() const {
  const int nphi = grid().nphi, nz = domain_.nz;
  if (nphi % 2 != 0)
    throw InputError("nphi = " + std::to_string(nphi) + " must be even (the axis pairs phi with phi + pi)");
  if (options_.omega && !(*options_.omega > 0 && *options_.omega < 2))
    throw InputError("omega = " + format_number(*options_.omega) + " is outside (0, 2), where SOR converges");
  control_.validate();
  if (!(options_.softening >= 0 && options_.softening <= domain_.zc(nz - 1)))
    throw InputError("softening " + format_number(options_.softening) + " must lie in [0, " +
                     format_number(domain_.zc(nz - 1)) + "], the top cell centre");
  if (options_.threads < 0) throw InputError("threads must not be negative (0: all cores)");
  if (options_.exchange && options_.exchange->parts() > nphi / 2 + 1)
    throw InputError(std::to_string(options_.exchange->parts()) + " processes are more than the " +
                     std::to_string(nphi / 2 + 1) + " angular harmonics of nphi = " + std::to_string(nphi) +
                     ": each needs at least one harmonic");
}

// The cells' angles, the plane fields and the spectra of every harmonic.
void CylindricalSolver::allocate_fields() {
  const CylindricalGrid& g = grid();
  const int nr = g.nr, nphi = g.nphi, nz = domain_.nz;
  cos_phi_.resize(nphi);
  sin_phi_.resize(nphi);
  for (int k = 0; k < nphi; ++k) {
    cos_phi_[k] = std::cos(g.phic(k));
    sin_phi_[k] = std::sin(g.phic(k));
  }
  const std::size_t cells = g.cells(), nrc = 2 * static_cast<std::size_t>(nr) * nharm_;
  sigma_ = FftwBuffer(cells);
  sigma_hat_ = FftwBuffer(nrc);
  top_ = FftwBuffer(cells);
  top_hat_ = FftwBuffer(nrc);
  plane_hat_ = FftwBuffer(nrc);
  side_ = FftwBuffer(static_cast<std::size_t>(nphi) * nz);
  side_hat_ = FftwBuffer(2 * static_cast<std::size_t>(nz) * nharm_);
  phi_ = FftwBuffer(cells);
  level_ = FftwBuffer(cells);
  gr_.assign(cells, 0.0);
  gphi_.assign(cells, 0.0);
}

// Every harmonic's line matrices, factorised, and its omega: the given one or its optimal estimate.
void CylindricalSolver::build_harmonics() {
  harmonics_.resize(nharm_);
  for (int m = 0; m < nharm_; ++m) {
    Harmonic& h = harmonics_[m];
    h.m = m;
    h.lines = HarmonicLines(*coefficients_, m);
    const OmegaEstimate e = estimate_omega(*coefficients_, h.lines.kdiag);
    h.rho_jacobi = e.rho_jacobi;
    h.optimal_omega = e.optimal_omega;
    h.omega = options_.omega.value_or(h.optimal_omega);
  }
}

// With an exchange the harmonics are shared out by cost; only the owned ones hold a solution (and warm
// state).
void CylindricalSolver::assign_owners() {
  owner_.assign(nharm_, 0);
  if (options_.exchange) {
    std::vector<double> cost(nharm_);
    for (int m = 0; m < nharm_; ++m) cost[m] = harmonic_cost(harmonics_[m]);
    owner_ = assign_harmonics(cost, options_.exchange->parts());
    part_ = options_.exchange->part();
    status_records_.resize(4 * static_cast<std::size_t>(nharm_));
  }
  for (Harmonic& h : harmonics_)
    if (owner_[h.m] == part_) h.x = FftwBuffer(2 * static_cast<std::size_t>(grid().nr) * domain_.nz);
}

void CylindricalSolver::allocate_scratch() {
  direct_ = std::make_unique<const DirectHarmonicSolve>(grid().nr, domain_.nz);
  scratch_.resize(threads_);
  for (Scratch& s : scratch_) {
    s.direct = direct_->make_scratch();
    s.lines = LineScratch(grid().nr);
  }
}

// The angular transforms on all threads; the z transforms, which run inside the per-harmonic threads,
// each single-threaded.
void CylindricalSolver::plan_transforms() {
  const int nr = grid().nr, nz = domain_.nz;
  const unsigned flags = planner_flags(options_.planner);
  {
    Fftw::PlannerLock lock(threads_);
    const int n[] = {grid().nphi};
    ring_forward_ = FftwPlan(
        fftw_plan_many_dft_r2c(1, n, nr, sigma_.data(), nullptr, nr, 1, sigma_hat_.complex(), nullptr, nr, 1, flags));
    side_forward_ = FftwPlan(
        fftw_plan_many_dft_r2c(1, n, nz, side_.data(), nullptr, nz, 1, side_hat_.complex(), nullptr, nz, 1, flags));
    ring_backward_ = FftwPlan(
        fftw_plan_many_dft_c2r(1, n, nr, plane_hat_.complex(), nullptr, nr, 1, phi_.data(), nullptr, nr, 1, flags));
  }
  {
    Fftw::PlannerLock lock(1);
    for (Scratch& s : scratch_) direct_->plan(s.direct, flags);
  }
  bool planned = ring_forward_ && side_forward_ && ring_backward_;
  for (const Scratch& s : scratch_) planned = planned && static_cast<bool>(s.direct.column_fft);
  if (!planned)
    throw InputError("FFTW could not plan the cylindrical transforms (planner 'wisdom-only' without wisdom?)");
  Fftw::save_wisdom(options_.planner);
  // Planning may have written into the arrays.
  for (FftwBuffer* b : {&sigma_, &sigma_hat_, &side_, &side_hat_, &top_, &top_hat_, &plane_hat_, &phi_, &level_})
    std::fill_n(b->data(), b->size(), 0.0);
}

CylindricalSolver::~CylindricalSolver() = default;

std::string CylindricalSolver::options() const {
  std::string s = "method=" + std::string(solve_method_name(control_.method));
  s += " omega=" + (options_.omega ? format_number(*options_.omega) : std::string("auto"));
  s += " multipole=" + (options_.exact_boundary ? std::string("exact") : std::to_string(options_.multipole_order));
  s += " nz=" + std::to_string(domain_.nz) + " hz=" + format_number(domain_.hz);
  s += " tol=" + format_number(control_.tol) + " max_iter=" + std::to_string(control_.max_iter);
  s += " budget=" + std::to_string(control_.budget) + " start=" + std::string(start_mode_name(control_.start));
  s += " softening=" + format_number(options_.softening);
  s += " planner=" + std::string(planner_name(options_.planner)) + " threads=" + std::to_string(threads_);
  return s;
}

// Relative cost of a harmonic, for sharing them out (omega_estimate.hpp); the direct method costs the
// same for every m.
double CylindricalSolver::harmonic_cost(const Harmonic& h) const {
  if (control_.method == SolveMethod::direct) return 1;
  return sor_cost(h.omega, h.rho_jacobi);
}

// Harmonic m's equations on the loaded sources.
HarmonicSystem CylindricalSolver::system(const Harmonic& h) const {
  const std::size_t line = 2 * static_cast<std::size_t>(grid().nr);
  return HarmonicSystem(*coefficients_, h.lines,
                        {sigma_hat_.data() + h.m * line, top_hat_.data() + h.m * line,
                         side_hat_.data() + 2 * static_cast<std::size_t>(h.m) * domain_.nz});
}

// ---- Solving one harmonic ----

void CylindricalSolver::start(Harmonic& h) {
  const int nr = grid().nr, nz = domain_.nz;
  double* x = h.x.data();
  if (control_.start == StartMode::cold) std::fill_n(x, h.x.size(), 0.0);
  if (control_.start != StartMode::boundary) return;
  // The side value of each line carried inwards with the regular interior profile (r / R)^m.
  const double* side = side_hat_.data() + 2 * static_cast<std::size_t>(h.m) * nz;
  for (int i = 0; i < nr; ++i) {
    const double p = std::pow(grid().rc(i) / grid().radius(), h.m);
    for (int j = 0; j < nz; ++j) {
      x[(static_cast<std::size_t>(j) * nr + i) * 2] = p * side[2 * j];
      x[(static_cast<std::size_t>(j) * nr + i) * 2 + 1] = p * side[2 * j + 1];
    }
  }
}

// Each harmonic is judged by its share of the global relative residual, ||b_m - A x_m|| / ||b||, and
// is done at tol / sqrt(harmonics): then ||b - A x|| / ||b|| <= tol over all of them, while a harmonic
// that carries little of the sources (or only round-off) needs little relative accuracy of its own.
// That is also what makes warm starts pay: after a small change only the change has to be removed.
void CylindricalSolver::record(Harmonic& h, long iterations, double residual2) const {
  const double share = source_norm2_ > 0 ? std::sqrt(residual2 / source_norm2_) : 0.0;
  h.residual_norm2 = residual2;
  h.status = {iterations, share, share <= harmonic_tolerance()};
}

double CylindricalSolver::harmonic_tolerance() const { return control_.tol / std::sqrt(double(nharm_)); }

// Tolerance mode: sweep until the harmonic's share meets harmonic_tolerance(); fixed-budget mode:
// exactly `budget` sweeps, the residual measured after the last one.
void CylindricalSolver::sor(Harmonic& h, Scratch& s) {
  const HarmonicSystem a = system(h);
  double* x = h.x.data();
  long it = 0;
  double r2 = 0;
  if (control_.budget > 0) {
    for (it = 0; it < control_.budget; ++it) r2 = a.sweep(h.omega, x, it + 1 == control_.budget, s.lines);
  } else {
    const double target2 = harmonic_tolerance() * harmonic_tolerance() * source_norm2_;
    r2 = a.residual2(x, s.lines.f());
    while (r2 > target2 && it < control_.max_iter && std::isfinite(r2)) {
      r2 = a.sweep(h.omega, x, true, s.lines);
      ++it;
    }
  }
  record(h, it, r2);
}

// The same discrete equations solved exactly (direct_harmonic_solve.hpp).
void CylindricalSolver::direct(Harmonic& h, Scratch& s) {
  const HarmonicSystem a = system(h);
  direct_->solve(a, s.direct, s.lines, h.x.data());
  record(h, 0, a.residual2(h.x.data(), s.lines.f()));
}

void CylindricalSolver::solve_one(Harmonic& h, Scratch& s) {
  if (source_norm2_ == 0) {  // no mass and zero boundary: the solution is zero
    std::fill_n(h.x.data(), h.x.size(), 0.0);
    record(h, 0, 0.0);
    return;
  }
  if (control_.method == SolveMethod::direct) {
    direct(h, s);
  } else {
    start(h);
    sor(h, s);
  }
}

// ---- Steps of a solve ----

void CylindricalSolver::transform_density() { ring_forward_.execute(); }

// Side and top values from the multipole expansion (or the exact potential of a test), transformed
// along phi like sigma, and the norms of every harmonic's sources.
void CylindricalSolver::set_boundary_values() {
  if (options_.exact_boundary) {
    fill_boundary(domain_, options_.exact_boundary, side_.span(), top_.span());
  } else {
    multipole_->compute(domain_, sigma_.span());
    multipole_->evaluate_boundary(domain_, side_.span(), top_.span());
  }
  side_forward_.execute();
  ring_forward_.execute_r2c(top_.data(), top_hat_.complex());
  measure_sources();
}

// ||b_m||^2: the bottom and top lines in full, the outer column of the lines between.
void CylindricalSolver::measure_sources() {
  const int nr = grid().nr, nz = domain_.nz;
  double* f = scratch_[0].lines.f();
  source_norm2_ = 0;
  for (Harmonic& h : harmonics_) {
    const HarmonicSystem a = system(h);
    double sum = 0;
    for (int j : {0, nz - 1}) {
      a.line_rhs(j, nullptr, f);
      for (int n = 0; n < 2 * nr; ++n) sum += f[n] * f[n];
    }
    const double* side = side_hat_.data() + 2 * static_cast<std::size_t>(h.m) * nz;
    const double b = 2 * coefficients_->a_out[nr - 1];
    for (int j = 1; j + 1 < nz; ++j) sum += b * b * (side[2 * j] * side[2 * j] + side[2 * j + 1] * side[2 * j + 1]);
    h.source_norm2 = sum;
    source_norm2_ += sum;
  }
}

void CylindricalSolver::prepare_sources() {
  if (sources_ready_) return;
  transform_density();
  set_boundary_values();
  sources_ready_ = true;
}

// Harmonics in parallel, dynamically scheduled from m = 0 upwards: the low harmonics need the most
// sweeps, so they start first and the cheap high ones fill the gaps.
void CylindricalSolver::solve_harmonics() {
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int m = 0; m < nharm_; ++m)
    if (owner_[m] == part_) solve_one(harmonics_[m], scratch_[omp_get_thread_num()]);
  share_statuses();
}

void CylindricalSolver::share_statuses() {
  if (!options_.exchange) return;
  double* rec = status_records_.data();
  for (const Harmonic& h : harmonics_) {
    double* r = rec + 4 * h.m;
    r[0] = h.residual_norm2, r[1] = static_cast<double>(h.status.iterations), r[2] = h.status.residual;
    r[3] = h.status.converged ? 1 : 0;
  }
  options_.exchange->share(rec, 4, owner_);
  for (Harmonic& h : harmonics_) {
    const double* r = rec + 4 * h.m;
    h.residual_norm2 = r[0];
    h.status = {static_cast<long>(r[1]), r[2], r[3] != 0};
  }
}

// Totals of the report; in tolerance mode a harmonic that missed the tolerance fails the solve.
void CylindricalSolver::summarise_harmonics() {
  double r2 = 0;
  long iterations = 0;
  bool converged = true, finite = true;
  const Harmonic* worst = nullptr;
  for (const Harmonic& h : harmonics_) {
    r2 += h.residual_norm2;
    iterations += h.status.iterations;
    converged = converged && h.status.converged;
    finite = finite && std::isfinite(h.residual_norm2);
    if (!h.status.converged && (!worst || !(h.status.residual <= worst->status.residual))) worst = &h;
  }
  report_.iterations = iterations;
  report_.residual = source_norm2_ > 0 ? std::sqrt(r2 / source_norm2_) : 0.0;
  report_.converged = finite && (converged || report_.residual <= control_.tol);
  if (!finite)
    throw SolveError("cylindrical solve produced a non-finite potential (residual " + format_number(report_.residual) +
                     ")");
  if (worst && control_.method == SolveMethod::sor && control_.budget == 0)
    throw SolveError("SOR did not converge for harmonic m = " + std::to_string(worst->m) +
                     " within max_iter = " + std::to_string(control_.max_iter) + " sweeps: relative residual " +
                     format_number(worst->status.residual) + " > tol / sqrt(harmonics) = " +
                     format_number(harmonic_tolerance()) + " (omega " + format_number(worst->omega) + ")");
}

// Spectrum of Phi at height z: between cell centres linear; below the first centre the line through
// the ghost value, Phi(z) = Phi_{1/2} - 2 pi sigma (hz/2 - z), which at z = 0 is docs/design.md's
// second-order in-plane value Phi(0) = Phi_{1/2} - pi hz sigma.
void CylindricalSolver::plane_spectrum(double z) {
  const int nr = grid().nr;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  const double hz = domain_.hz, u = z / hz - 0.5;
  const int j = u < 0 ? 0 : std::min(static_cast<int>(u), domain_.nz - 2);
  const double t = u < 0 ? 0.0 : u - j;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int m = 0; m < nharm_; ++m) {
    if (owner_[m] != part_) continue;  // shared below
    const double* x = harmonics_[m].x.data();
    double* out = plane_hat_.data() + m * line;
    if (u < 0) {
      const double* s = sigma_hat_.data() + m * line;
      for (std::size_t n = 0; n < line; ++n) out[n] = x[n] - 2 * pi * s[n] * (0.5 * hz - z);
    } else {
      for (std::size_t n = 0; n < line; ++n) out[n] = (1 - t) * x[j * line + n] + t * x[(j + 1) * line + n];
    }
  }
  // The one collective that assembles the in-plane result of a distributed run.
  if (options_.exchange) options_.exchange->share(plane_hat_.data(), line, owner_);
}

void CylindricalSolver::inverse_transform(double* out) {
  ring_backward_.execute_c2r(plane_hat_.complex(), out);
  const double scale = 1.0 / grid().nphi;
  for (std::size_t c = 0; c < grid().cells(); ++c) out[c] *= scale;
}

const SolveReport& CylindricalSolver::solve() {
  report_.clear();
  solved_ = false;
  auto t = PhaseClock::now();
  transform_density();
  report_.add_phase("angular-fft", lap_seconds(t));
  set_boundary_values();
  sources_ready_ = true;
  report_.add_phase("boundary", lap_seconds(t));
  solve_harmonics();
  report_.add_phase("harmonics", lap_seconds(t));
  summarise_harmonics();
  plane_spectrum(options_.softening);
  report_.add_phase("in-plane", lap_seconds(t));
  inverse_transform(phi_.data());
  report_.add_phase("inverse-fft", lap_seconds(t));
  for (double v : phi_.span())
    if (!std::isfinite(v)) throw SolveError("cylindrical solve produced a non-finite potential");
  solved_ = true;
  accel_report_.clear();
  return report_;
}

const HarmonicStatus& CylindricalSolver::solve_harmonic(int m) {
  require_harmonic(m);
  if (owner_[m] != part_)
    throw InputError("harmonic m = " + std::to_string(m) + " is solved by process " + std::to_string(owner_[m]) +
                     ", not by this one (" + std::to_string(part_) + ")");
  Harmonic& h = harmonics_[m];
  prepare_sources();
  solve_one(h, scratch_[0]);
  if (!h.status.converged && control_.method == SolveMethod::sor && control_.budget == 0)
    throw SolveError("SOR did not converge for harmonic m = " + std::to_string(m) +
                     " within max_iter = " + std::to_string(control_.max_iter) + " sweeps: relative residual " +
                     format_number(h.status.residual));
  return h.status;
}

void CylindricalSolver::potential_at_height(double z, std::span<double> out) {
  if (!(z >= 0 && z <= domain_.zc(domain_.nz - 1)))
    throw InputError("height " + format_number(z) + " lies outside [0, " + format_number(domain_.zc(domain_.nz - 1)) +
                     "]");
  if (out.size() != grid().cells()) throw InputError("potential_at_height: output length differs from the cells");
  plane_spectrum(z);
  inverse_transform(level_.data());
  std::copy_n(level_.data(), out.size(), out.data());
}

// g = -grad Phi in the plane by second-order differences (cylindrical_differences.hpp).
const SolveReport& CylindricalSolver::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = PhaseClock::now();
  cylindrical_differences(grid(), phi_.data(), gr_.data(), gphi_.data(), threads_);
  accel_report_.add_phase("differences", lap_seconds(t));
  return accel_report_;
}

}  // namespace diskgrav
