// Cylindrical backend: angular FFT + per-harmonic (r, z) Laplace problems by block SOR or directly
// (docs/method.md §2.1; the derivation and measured numbers are in docs/cylindrical-solver.md).
//
// Per harmonic m the potential Phi_m(r, z) solves (1/r) d/dr(r dPhi/dr) - m^2/r^2 Phi + d2Phi/dz2 = 0 for
// z > 0 with dPhi/dz = 2 pi sigma_m at z = 0 and Dirichlet values on the side r = R and the top z = zmax.
// Finite volumes on the cells (r_i, z_j): the flux balance of cell (i, j), divided by hr hz hphi, reads
//   a_in_i (P_i - P_{i-1}) + a_out_i (P_i - P_{i+1}) + (m^2 / r_i) P_i + c_i (2 P_j - P_{j-1} - P_{j+1}) = 0
// with a_in_i = r_{i-1/2} / hr^2 (zero at the axis face: the axis carries no flux, which keeps every m
// regular), a_out_i = r_{i+1/2} / hr^2, c_i = r_i / hz^2. It is symmetric positive definite. Ghost cells
// close it: at the bottom (P_0 - P_{-1}) / hz = 2 pi sigma (docs/design.md), at the side and top faces
// P_ghost = 2 P_face - P_inside. So a line j has the tridiagonal matrix T = K_m + dz C with dz = 1 at the
// bottom line, 2 inside, 3 at the top line, and the sources b sit on the bottom and top lines and the
// outer column. The operator is real: the real and imaginary parts of a harmonic are two independent
// real problems with the same matrix, stored interleaved so one Thomas pass solves both.
#include "diskgrav/cylindrical_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"

namespace diskgrav {

namespace {
constexpr double pi = std::numbers::pi;

// Lines: 0 bottom (dz = 1), 1 interior (dz = 2), 2 top (dz = 3).
int line_kind(int j, int nz) { return j == 0 ? 0 : j == nz - 1 ? 2 : 1; }

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Sturm count: eigenvalues below x of the symmetric tridiagonal matrix with diagonal d and squared
// off-diagonals e2 (the number of negative pivots of T - x I).
int eigenvalues_below(const std::vector<double>& d, const std::vector<double>& e2, double x) {
  int count = 0;
  double q = 1;
  for (std::size_t i = 0; i < d.size(); ++i) {
    q = d[i] - x - (i > 0 ? e2[i - 1] / q : 0.0);
    if (q == 0) q = -1e-300;
    if (q < 0) ++count;
  }
  return count;
}

// The k-th smallest eigenvalue (k from 0) in [lo, hi] by bisection on the Sturm count, down to the
// last bit (the midpoint no longer moves).
double tridiagonal_eigenvalue(const std::vector<double>& d, const std::vector<double>& e2, int k, double lo,
                              double hi) {
  for (;;) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) return mid;
    (eigenvalues_below(d, e2, mid) > k ? hi : lo) = mid;
  }
}

void check_density(std::span<const double> sigma, int nr) {
  for (std::size_t c = 0; c < sigma.size(); ++c)
    if (!std::isfinite(sigma[c]) || sigma[c] < 0)
      throw InputError("density at cell (k=" + std::to_string(c / nr) + ", i=" + std::to_string(c % nr) + ") is " +
                       std::to_string(sigma[c]) + ": must be finite and non-negative");
}
}  // namespace

// One angular harmonic m: its line matrices, omega, and its solution, which is the warm state. Each
// harmonic owns its data, so a distributed run can hand harmonics to ranks.
struct CylindricalSolver::Harmonic {
  int m = 0;
  double omega = 1, optimal_omega = 1, rho_jacobi = 0;
  double source_norm2 = 0;    // ||b_m||^2
  double residual_norm2 = 0;  // ||b_m - A x_m||^2 after the last solve
  std::vector<double> kdiag;  // diagonal of the radial operator K_m, m^2 / r_i included
  // Line matrix T = K_m + dz C of the bottom, interior and top lines: diagonal and Thomas factors.
  std::array<std::vector<double>, 3> diag, inv, g;
  FftwBuffer x;  // nz lines of nr (re, im) pairs
  HarmonicStatus status;
};

// Work space of one thread: the direct method's lines and the complex columns of its DCT-IV with
// their own plan, and line-sized buffers.
struct CylindricalSolver::Scratch {
  FftwBuffer work;     // 2 nr nz: nz lines of nr (re, im) pairs, as a harmonic's solution
  FftwBuffer columns;  // 2 nr columns of nz/2 complex values, each column contiguous
  FftwBuffer lines;    // f, r: 2 nr each; diag, inv, g: nr each
  FftwPlan column_fft;
  double* f() const { return lines.data(); }
  double* r(int nr) const { return lines.data() + 2 * nr; }
  double* diag(int nr) const { return lines.data() + 4 * nr; }
  double* inv(int nr) const { return lines.data() + 5 * nr; }
  double* g(int nr) const { return lines.data() + 6 * nr; }
};

SolveMethod parse_solve_method(std::string_view name) {
  if (name == "sor") return SolveMethod::sor;
  if (name == "direct") return SolveMethod::direct;
  throw InputError("unknown method '" + std::string(name) + "' (known: sor, direct)");
}
std::string_view solve_method_name(SolveMethod m) { return m == SolveMethod::sor ? "sor" : "direct"; }

StartMode parse_start_mode(std::string_view name) {
  for (StartMode s : {StartMode::warm, StartMode::cold, StartMode::boundary})
    if (start_mode_name(s) == name) return s;
  throw InputError("unknown start '" + std::string(name) + "' (known: warm, cold, boundary)");
}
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

CylindricalSolver::CylindricalSolver(const CylindricalGrid& grid, const CylindricalOptions& options)
    : domain_(resolve_domain(grid, options)), options_(options), control_(options.control) {
  auto t = PhaseClock::now();
  const int nr = grid.nr, nphi = grid.nphi, nz = domain_.nz;
  if (nphi % 2 != 0)
    throw InputError("nphi = " + std::to_string(nphi) + " must be even (the axis pairs phi with phi + pi)");
  if (options_.omega != 0 && !(options_.omega > 0 && options_.omega < 2))
    throw InputError("omega = " + format_number(options_.omega) + " is outside (0, 2) (0: per-harmonic optimum)");
  control_.validate();
  if (!(options_.softening >= 0 && options_.softening <= domain_.zc(nz - 1)))
    throw InputError("softening " + format_number(options_.softening) + " must lie in [0, " +
                     format_number(domain_.zc(nz - 1)) + "], the top cell centre");
  if (options_.threads < 0) throw InputError("threads must not be negative (0: all cores)");
  if (options_.exchange && options_.exchange->parts() > nphi / 2 + 1)
    throw InputError(std::to_string(options_.exchange->parts()) + " processes are more than the " +
                     std::to_string(nphi / 2 + 1) + " angular harmonics of nphi = " + std::to_string(nphi) +
                     ": each needs at least one harmonic");
  multipole_ = std::make_unique<MultipoleExpansion>(options_.multipole_order);
  require_memory(memory_bytes(grid, options_),
                 "cylindrical grid " + std::to_string(nr) + " x " + std::to_string(nphi) + " x " + std::to_string(nz));
  threads_ = Fftw::resolve_threads(options_.threads);
  nharm_ = nphi / 2 + 1;

  const double hr = grid.hr, hz = domain_.hz;
  a_in_.resize(nr);
  a_out_.resize(nr);
  c_.resize(nr);
  inv_r_.resize(nr);
  src_.resize(nr);
  for (int i = 0; i < nr; ++i) {
    a_in_[i] = i * hr / (hr * hr);
    a_out_[i] = (i + 1) * hr / (hr * hr);
    c_[i] = grid.rc(i) / (hz * hz);
    inv_r_[i] = 1 / grid.rc(i);
    src_[i] = -2 * pi * grid.rc(i) / hz;  // b of the bottom line: -c_i * 2 pi hz sigma
  }
  cos_phi_.resize(nphi);
  sin_phi_.resize(nphi);
  for (int k = 0; k < nphi; ++k) {
    cos_phi_[k] = std::cos(grid.phic(k));
    sin_phi_[k] = std::sin(grid.phic(k));
  }

  const std::size_t cells = grid.cells(), nrc = 2 * static_cast<std::size_t>(nr) * nharm_;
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

  harmonics_.resize(nharm_);
  for (int m = 0; m < nharm_; ++m) {
    Harmonic& h = harmonics_[m];
    h.m = m;
    h.kdiag.resize(nr);
    for (int i = 0; i < nr; ++i) h.kdiag[i] = a_in_[i] + a_out_[i] * (i == nr - 1 ? 2 : 1) + double(m) * m * inv_r_[i];
    for (int kind = 0; kind < 3; ++kind) {
      h.diag[kind].resize(nr);
      h.inv[kind].resize(nr);
      h.g[kind].resize(nr);
      for (int i = 0; i < nr; ++i) h.diag[kind][i] = h.kdiag[i] + (kind + 1) * c_[i];
      factorise(h.diag[kind].data(), h.inv[kind].data(), h.g[kind].data());
    }
    estimate_omega(h);
    h.omega = options_.omega > 0 ? options_.omega : h.optimal_omega;
  }
  // Only the owned harmonics hold a solution (and warm state).
  owner_.assign(nharm_, 0);
  if (options_.exchange) {
    std::vector<double> cost(nharm_);
    for (int m = 0; m < nharm_; ++m) cost[m] = harmonic_cost(harmonics_[m]);
    owner_ = assign_harmonics(cost, options_.exchange->parts());
    part_ = options_.exchange->part();
    status_records_.resize(4 * static_cast<std::size_t>(nharm_));
  }
  for (Harmonic& h : harmonics_)
    if (owner_[h.m] == part_) h.x = FftwBuffer(2 * static_cast<std::size_t>(nr) * nz);

  twiddle_in_.resize(nz);
  twiddle_out_.resize(nz);
  for (int j = 0; j < nz / 2; ++j) {
    twiddle_in_[2 * j] = std::cos(pi * (4 * j + 1) / (4.0 * nz));
    twiddle_in_[2 * j + 1] = -std::sin(pi * (4 * j + 1) / (4.0 * nz));
    twiddle_out_[2 * j] = std::cos(pi * j / nz);
    twiddle_out_[2 * j + 1] = -std::sin(pi * j / nz);
  }
  scratch_.resize(threads_);
  for (Scratch& s : scratch_) {
    s.work = FftwBuffer(2 * static_cast<std::size_t>(nr) * nz);
    s.columns = FftwBuffer(2 * static_cast<std::size_t>(nr) * nz);
    s.lines = FftwBuffer(7 * static_cast<std::size_t>(nr));
  }
  const unsigned flags = planner_flags(options_.planner);
  {
    Fftw::PlannerLock lock(threads_);
    const int n[] = {nphi};
    ring_forward_ = FftwPlan(
        fftw_plan_many_dft_r2c(1, n, nr, sigma_.data(), nullptr, nr, 1, sigma_hat_.complex(), nullptr, nr, 1, flags));
    side_forward_ = FftwPlan(
        fftw_plan_many_dft_r2c(1, n, nz, side_.data(), nullptr, nz, 1, side_hat_.complex(), nullptr, nz, 1, flags));
    ring_backward_ = FftwPlan(
        fftw_plan_many_dft_c2r(1, n, nr, plane_hat_.complex(), nullptr, nr, 1, phi_.data(), nullptr, nr, 1, flags));
  }
  {
    // The z transforms run inside the per-harmonic threads, so each is planned single-threaded, and
    // without FFTW's buffered solvers, which allocate a buffer on every execution (fftw3.h's
    // FFTW_NO_BUFFERING; Rader's and Bluestein's algorithms for large prime factors of nz/2 still do).
    Fftw::PlannerLock lock(1);
    const int n[] = {nz / 2};
    for (Scratch& s : scratch_)
      s.column_fft =
          FftwPlan(fftw_plan_many_dft(1, n, 2 * nr, s.columns.complex(), nullptr, 1, nz / 2, s.columns.complex(),
                                      nullptr, 1, nz / 2, FFTW_FORWARD, flags | FFTW_NO_BUFFERING));
  }
  bool planned = ring_forward_ && side_forward_ && ring_backward_;
  for (const Scratch& s : scratch_) planned = planned && static_cast<bool>(s.column_fft);
  if (!planned)
    throw InputError("FFTW could not plan the cylindrical transforms (planner 'wisdom-only' without wisdom?)");
  Fftw::save_wisdom(options_.planner);
  // Planning may have written into the arrays.
  for (FftwBuffer* b : {&sigma_, &sigma_hat_, &side_, &side_hat_, &top_, &top_hat_, &plane_hat_, &phi_, &level_})
    std::fill_n(b->data(), b->size(), 0.0);
  setup_seconds_ = lap_seconds(t);
}

CylindricalSolver::~CylindricalSolver() = default;

std::string CylindricalSolver::options() const {
  std::string s = "method=" + std::string(solve_method_name(control_.method));
  s += " omega=" + (options_.omega > 0 ? format_number(options_.omega) : std::string("auto"));
  s += " multipole=" + (options_.exact_boundary ? std::string("exact") : std::to_string(options_.multipole_order));
  s += " nz=" + std::to_string(domain_.nz) + " hz=" + format_number(domain_.hz);
  s += " tol=" + format_number(control_.tol) + " max_iter=" + std::to_string(control_.max_iter);
  s += " budget=" + std::to_string(control_.budget) + " start=" + std::string(start_mode_name(control_.start));
  s += " softening=" + format_number(options_.softening);
  s += " planner=" + std::string(planner_name(options_.planner)) + " threads=" + std::to_string(threads_);
  return s;
}

// ---- Harmonics ----

int CylindricalSolver::harmonic_count() const { return nharm_; }

void CylindricalSolver::require_harmonic(int m) const {
  if (m < 0 || m >= nharm_)
    throw InputError("harmonic m = " + std::to_string(m) + " is outside 0 .. " + std::to_string(nharm_ - 1));
}

double CylindricalSolver::omega(int m) const {
  require_harmonic(m);
  return harmonics_[m].omega;
}
double CylindricalSolver::jacobi_radius(int m) const {
  require_harmonic(m);
  return harmonics_[m].rho_jacobi;
}
double CylindricalSolver::optimal_omega(int m) const {
  require_harmonic(m);
  return harmonics_[m].optimal_omega;
}
const HarmonicStatus& CylindricalSolver::harmonic_status(int m) const {
  require_harmonic(m);
  return harmonics_[m].status;
}
int CylindricalSolver::harmonic_owner(int m) const {
  require_harmonic(m);
  return owner_[m];
}

// Relative cost of a harmonic, for sharing them out: SOR needs about 1 / -ln(rho) sweeps per decade,
// rho the spectral radius of the SOR iteration (Young: omega - 1 from the optimum on, larger below it,
// sqrt(rho) = (omega rho_J + sqrt(omega^2 rho_J^2 - 4 (omega - 1))) / 2); m = 0 has rho_J nearest 1.
// The direct method costs the same for every m.
double CylindricalSolver::harmonic_cost(const Harmonic& h) const {
  if (control_.method == SolveMethod::direct) return 1;
  const double w = h.omega, r = h.rho_jacobi, disc = w * w * r * r - 4 * (w - 1);
  const double root = disc > 0 ? 0.5 * (w * r + std::sqrt(disc)) : 0.0;
  const double rho = std::clamp(disc > 0 ? root * root : w - 1, 1e-12, 1 - 1e-15);
  return 1 + 1 / -std::log(rho);
}

void CylindricalSolver::set_omega(int m, double omega) {
  require_harmonic(m);
  if (!(omega > 0 && omega < 2))
    throw InputError("omega = " + format_number(omega) + " is outside (0, 2), where SOR converges");
  harmonics_[m].omega = omega;
}

void CylindricalSolver::set_control(const SolveControl& control) {
  control.validate();
  control_ = control;
}

void CylindricalSolver::reset_solution() {
  for (Harmonic& h : harmonics_) std::fill_n(h.x.data(), h.x.size(), 0.0);
}

std::size_t CylindricalSolver::warm_state_size() const {
  std::size_t n = 0;
  for (const Harmonic& h : harmonics_) n += h.x.size();
  return n;
}

void CylindricalSolver::copy_warm_state(std::span<double> out) const {
  if (out.size() != warm_state_size()) throw InputError("warm state: wrong output length");
  double* o = out.data();
  for (const Harmonic& h : harmonics_) o = std::copy_n(h.x.data(), h.x.size(), o);
}

void CylindricalSolver::set_warm_state(std::span<const double> state) {
  if (state.size() != warm_state_size())
    throw InputError("warm state has " + std::to_string(state.size()) + " values, the solver needs " +
                     std::to_string(warm_state_size()));
  const double* s = state.data();
  for (Harmonic& h : harmonics_) {
    std::copy_n(s, h.x.size(), h.x.data());
    s += h.x.size();
  }
}

// Young's theory of block SOR for a consistently ordered (block tridiagonal in z) SPD matrix:
// omega_opt = 2 / (1 + sqrt(1 - rho_J^2)), rho_J the spectral radius of the line-Jacobi iteration
// D^-1 (L + U). The operator A = K_m (x) I + C (x) L_z separates: on u (x) w with K_m u = mu C u the
// line-Jacobi iteration acts as (mu + Dz)^-1 E on w, Dz = diag(1, 2, .., 2, 3) and E the unit
// off-diagonals of L_z. Its largest eigenvalue falls as mu grows, so rho_J belongs to the smallest mu.
// Both are eigenvalues of symmetric tridiagonal matrices, found by Sturm bisection: rho_J is exact, not
// an estimate from model problems, and it differs strongly between m = 0 and high m.
void CylindricalSolver::estimate_omega(Harmonic& h) const {
  const int nr = grid().nr, nz = domain_.nz;
  // mu_min: C^-1/2 K_m C^-1/2.
  std::vector<double> d(nr), e2(nr - 1);
  double hi = 0;
  for (int i = 0; i < nr; ++i) {
    d[i] = h.kdiag[i] / c_[i];
    if (i + 1 < nr) e2[i] = a_out_[i] * a_out_[i] / (c_[i] * c_[i + 1]);
  }
  for (int i = 0; i < nr; ++i)
    hi = std::max(hi, d[i] + (i > 0 ? std::sqrt(e2[i - 1]) : 0) + (i + 1 < nr ? std::sqrt(e2[i]) : 0));
  const double mu = tridiagonal_eigenvalue(d, e2, 0, 0.0, hi);
  // rho_J: (mu + Dz)^-1/2 E (mu + Dz)^-1/2, eigenvalues in (-1, 1).
  std::vector<double> dz(nz, 0.0), f2(nz - 1);
  for (int j = 0; j + 1 < nz; ++j) f2[j] = 1 / ((mu + line_kind(j, nz) + 1) * (mu + line_kind(j + 1, nz) + 1));
  h.rho_jacobi = tridiagonal_eigenvalue(dz, f2, nz - 1, 0.0, 1.0);
  h.optimal_omega = 2 / (1 + std::sqrt((1 - h.rho_jacobi) * (1 + h.rho_jacobi)));
}

// ---- Line algebra ----

// Thomas factors of the line matrix with diagonal diag, sub-diagonal -a_in and super-diagonal -a_out:
// pivots den_i = diag_i - a_in_i g_{i-1}, stored as inv_i = 1 / den_i and g_i = a_out_i / den_i (no
// super-diagonal in the last row). The matrix is diagonally dominant, so no pivoting is needed.
void CylindricalSolver::factorise(const double* diag, double* inv, double* g) const {
  const int nr = grid().nr;
  for (int i = 0; i < nr; ++i) {
    const double den = diag[i] - (i > 0 ? a_in_[i] * g[i - 1] : 0.0);
    inv[i] = 1 / den;
    g[i] = (i + 1 < nr ? a_out_[i] : 0.0) * inv[i];
  }
}

// Solves T y = f in place for both interleaved components: y_i = (f_i + a_in_i y_{i-1}) inv_i forward,
// then y_i += g_i y_{i+1} backward.
void CylindricalSolver::thomas_solve(const double* inv, const double* g, double* f) const {
  const int nr = grid().nr;
  f[0] *= inv[0];
  f[1] *= inv[0];
  for (int i = 1; i < nr; ++i) {
    f[2 * i] = (f[2 * i] + a_in_[i] * f[2 * i - 2]) * inv[i];
    f[2 * i + 1] = (f[2 * i + 1] + a_in_[i] * f[2 * i - 1]) * inv[i];
  }
  for (int i = nr - 2; i >= 0; --i) {
    f[2 * i] += g[i] * f[2 * i + 2];
    f[2 * i + 1] += g[i] * f[2 * i + 3];
  }
}

// f = b_j, the sources of line j: -2 pi r_i sigma_m / hz on the bottom line, 2 c_i Phi_top on the top
// line, 2 a_out Phi_side in the outer column; plus c_i (x_{j-1} + x_{j+1}) when x is given.
void CylindricalSolver::line_rhs(const Harmonic& h, int j, const double* x, double* f) const {
  const int nr = grid().nr, nz = domain_.nz;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  const double* below = x && j > 0 ? x + (j - 1) * line : nullptr;
  const double* above = x && j + 1 < nz ? x + (j + 1) * line : nullptr;
  for (int i = 0; i < nr; ++i) {
    double re = 0, im = 0;
    if (below) re += below[2 * i], im += below[2 * i + 1];
    if (above) re += above[2 * i], im += above[2 * i + 1];
    f[2 * i] = c_[i] * re;
    f[2 * i + 1] = c_[i] * im;
  }
  if (j == 0) {
    const double* s = sigma_hat_.data() + h.m * line;
    for (int i = 0; i < nr; ++i) {
      f[2 * i] += src_[i] * s[2 * i];
      f[2 * i + 1] += src_[i] * s[2 * i + 1];
    }
  }
  if (j == nz - 1) {
    const double* t = top_hat_.data() + h.m * line;
    for (int i = 0; i < nr; ++i) {
      f[2 * i] += 2 * c_[i] * t[2 * i];
      f[2 * i + 1] += 2 * c_[i] * t[2 * i + 1];
    }
  }
  const double* side = side_hat_.data() + 2 * static_cast<std::size_t>(h.m) * nz;
  f[line - 2] += 2 * a_out_[nr - 1] * side[2 * j];
  f[line - 1] += 2 * a_out_[nr - 1] * side[2 * j + 1];
}

// ||b_j - (A x)_j||^2 of line j; f is scratch.
double CylindricalSolver::line_residual2(const Harmonic& h, int j, double* f) const {
  const int nr = grid().nr;
  const double* x = h.x.data();
  const double* xj = x + 2 * static_cast<std::size_t>(nr) * j;
  const double* d = h.diag[line_kind(j, domain_.nz)].data();
  line_rhs(h, j, x, f);
  double sum = 0;
  for (int i = 0; i < nr; ++i)
    for (int c = 0; c < 2; ++c) {
      double r = f[2 * i + c] - d[i] * xj[2 * i + c];
      if (i > 0) r += a_in_[i] * xj[2 * i - 2 + c];
      if (i + 1 < nr) r += a_out_[i] * xj[2 * i + 2 + c];
      sum += r * r;
    }
  return sum;
}

double CylindricalSolver::residual2(const Harmonic& h, Scratch& s) const {
  double sum = 0;
  for (int j = 0; j < domain_.nz; ++j) sum += line_residual2(h, j, s.f());
  return sum;
}

// One block-SOR sweep, lines bottom to top: line j is solved exactly (Thomas) for the current values of
// its neighbours, x_j* = T^-1 (b_j + C (x_{j-1} + x_{j+1})), then over-relaxed, x_j += omega (x_j* - x_j).
// When asked, returns ||b - A x||^2 after the sweep, computed one line behind the update (line j - 1 is
// final once line j is), so the residual costs no second pass over memory.
double CylindricalSolver::sweep(Harmonic& h, bool residual, Scratch& s) const {
  const int nr = grid().nr, nz = domain_.nz;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  double* x = h.x.data();
  double* f = s.f();
  const double omega = h.omega;
  double r2 = 0;
  for (int j = 0; j < nz; ++j) {
    const int kind = line_kind(j, nz);
    line_rhs(h, j, x, f);
    thomas_solve(h.inv[kind].data(), h.g[kind].data(), f);
    double* xj = x + j * line;
    for (std::size_t n = 0; n < line; ++n) xj[n] += omega * (f[n] - xj[n]);
    if (residual && j > 0) r2 += line_residual2(h, j - 1, s.r(nr));
  }
  if (residual) r2 += line_residual2(h, nz - 1, s.r(nr));
  return r2;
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
  long it = 0;
  double r2 = 0;
  if (control_.budget > 0) {
    for (it = 0; it < control_.budget; ++it) r2 = sweep(h, it + 1 == control_.budget, s);
  } else {
    const double target2 = harmonic_tolerance() * harmonic_tolerance() * source_norm2_;
    r2 = residual2(h, s);
    while (r2 > target2 && it < control_.max_iter && std::isfinite(r2)) {
      r2 = sweep(h, true, s);
      ++it;
    }
  }
  record(h, it, r2);
}

// X_k = sum_j x_j cos(pi (j + 1/2)(k + 1/2) / n) of every column of s.work (the 2 nr real sequences
// along z), in place, by the standard n/2-point complex FFT: v_j = (x_{2j} + i x_{n-1-2j}) t1_j,
// V = DFT(v), w_k = V_k t2_k, X_{2k} = Re w_k, X_{n-1-2k} = -Im w_k, with t1_j = e^{-i pi (4j + 1) / 4n}
// and t2_k = e^{-i pi k / n}. (FFTW's own REDFT11 allocates a buffer on every execution.)
void CylindricalSolver::dct4(Scratch& s) const {
  const std::size_t cols = 2 * static_cast<std::size_t>(grid().nr), n = domain_.nz, half = n / 2;
  double* w = s.work.data();
  double* v = s.columns.data();
  for (std::size_t j = 0; j < half; ++j) {
    const double* lo = w + 2 * j * cols;
    const double* hi = w + (n - 1 - 2 * j) * cols;
    const double tr = twiddle_in_[2 * j], ti = twiddle_in_[2 * j + 1];
    for (std::size_t c = 0; c < cols; ++c) {
      double* out = v + 2 * (c * half + j);
      out[0] = lo[c] * tr - hi[c] * ti;
      out[1] = lo[c] * ti + hi[c] * tr;
    }
  }
  s.column_fft.execute();
  for (std::size_t k = 0; k < half; ++k) {
    double* even = w + 2 * k * cols;
    double* odd = w + (n - 1 - 2 * k) * cols;
    const double tr = twiddle_out_[2 * k], ti = twiddle_out_[2 * k + 1];
    for (std::size_t c = 0; c < cols; ++c) {
      const double* in = v + 2 * (c * half + k);
      even[c] = in[0] * tr - in[1] * ti;
      odd[c] = -(in[0] * ti + in[1] * tr);
    }
  }
}

// The same discrete equations solved exactly. L_z (diagonal 1, 2, .., 2, 3, off-diagonals -1: a
// Neumann ghost at the bottom face, Dirichlet at the top face) has the eigenvectors
// w_k(j) = cos(pi (j + 1/2)(k + 1/2) / nz) with eigenvalues 4 sin^2(pi (k + 1/2) / (2 nz)): the DCT-IV,
// its own inverse up to nz / 2. Transformed in z, each mode k is one tridiagonal system
// (K_m + lambda_k C) u_k = b_k in r. The previous state is never read.
void CylindricalSolver::direct(Harmonic& h, Scratch& s) {
  const int nr = grid().nr, nz = domain_.nz;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  double* w = s.work.data();
  for (int j = 0; j < nz; ++j) line_rhs(h, j, nullptr, w + j * line);
  dct4(s);
  double* diag = s.diag(nr);
  for (int k = 0; k < nz; ++k) {
    const double sn = std::sin(pi * (k + 0.5) / (2 * nz)), lambda = 4 * sn * sn;
    for (int i = 0; i < nr; ++i) diag[i] = h.kdiag[i] + lambda * c_[i];
    factorise(diag, s.inv(nr), s.g(nr));
    thomas_solve(s.inv(nr), s.g(nr), w + k * line);
  }
  dct4(s);
  const double scale = 2.0 / nz;
  double* x = h.x.data();
  for (std::size_t n = 0; n < h.x.size(); ++n) x[n] = w[n] * scale;
  record(h, 0, residual2(h, s));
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
  // ||b_m||^2: the bottom and top lines in full, the outer column of the lines between.
  const int nr = grid().nr, nz = domain_.nz;
  double* f = scratch_[0].f();
  source_norm2_ = 0;
  for (Harmonic& h : harmonics_) {
    double sum = 0;
    for (int j : {0, nz - 1}) {
      line_rhs(h, j, nullptr, f);
      for (int n = 0; n < 2 * nr; ++n) sum += f[n] * f[n];
    }
    const double* side = side_hat_.data() + 2 * static_cast<std::size_t>(h.m) * nz;
    const double a = 2 * a_out_[nr - 1];
    for (int j = 1; j + 1 < nz; ++j) sum += a * a * (side[2 * j] * side[2 * j] + side[2 * j + 1] * side[2 * j + 1]);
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

// g = -grad Phi in the plane by second-order differences. g_r is central; in ring 0 its inner
// neighbour is ring 0 across the axis (phi + pi, at distance 2 hr from ring 1) by regularity; at the
// outer ring it is one-sided with three points. g_phi = -(1/r) dPhi/dphi, central and periodic.
const SolveReport& CylindricalSolver::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = PhaseClock::now();
  const int nr = grid().nr, nphi = grid().nphi;
  const double hr = grid().hr, hphi = grid().hphi();
  const double* f = phi_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int k = 0; k < nphi; ++k) {
    const std::size_t row = static_cast<std::size_t>(k) * nr;
    const std::size_t up = static_cast<std::size_t>((k + 1) % nphi) * nr;
    const std::size_t down = static_cast<std::size_t>((k + nphi - 1) % nphi) * nr;
    const std::size_t across = static_cast<std::size_t>((k + nphi / 2) % nphi) * nr;
    for (int i = 0; i < nr; ++i) {
      const std::size_t c = row + i;
      const double dphi_dr = i == 0        ? f[c + 1] - f[across]
                             : i == nr - 1 ? 3 * f[c] - 4 * f[c - 1] + f[c - 2]
                                           : f[c + 1] - f[c - 1];
      gr_[c] = -dphi_dr / (2 * hr);
      gphi_[c] = -(f[up + i] - f[down + i]) / (2 * hphi * grid().rc(i));
    }
  }
  accel_report_.add_phase("differences", lap_seconds(t));
  return accel_report_;
}

// ---- Cells, loading, read-back ----

Vec2 CylindricalSolver::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid().nr), k = static_cast<int>(cell / grid().nr);
  return {grid().rc(i) * cos_phi_[k], grid().rc(i) * sin_phi_[k]};
}

double CylindricalSolver::cell_area(std::size_t cell) const {
  return grid().cell_area(static_cast<int>(cell % grid().nr));
}

void CylindricalSolver::load_profile(const DensityField& field) {
  const CylindricalGrid& g = grid();
  double* s = sigma_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i)
      s[static_cast<std::size_t>(k) * g.nr + i] =
          field.sector_average(i * g.hr, (i + 1) * g.hr, k * g.hphi(), (k + 1) * g.hphi());
  check_density(sigma_.span(), g.nr);
  finish_load();
}

void CylindricalSolver::load_grid(std::span<const double> sigma) {
  const CylindricalGrid& g = grid();
  if (sigma.size() != g.cells())
    throw InputError("density has " + std::to_string(sigma.size()) + " values, the grid " + std::to_string(g.nr) +
                     " x " + std::to_string(g.nphi) + " has " + std::to_string(g.cells()) + " cells");
  check_density(sigma, g.nr);
  std::copy(sigma.begin(), sigma.end(), sigma_.data());
  finish_load();
}

void CylindricalSolver::deposit(const ParticleView& p) {
  cylindrical_particle_stencils(grid(), p, threads_, stencils_);
  const std::size_t nr = static_cast<std::size_t>(grid().nr), nphi = static_cast<std::size_t>(grid().nphi);
  // By ring on threads, each cell's charges added in particle order (line_buckets.hpp): a cloud spans
  // rings ia and ia + 1 (an axis cloud ring 0 alone), so ring i takes the cells of its own that the
  // particles of rings i and i - 1 hold.
  rings_.build(stencils_.size(), nr, [&](std::size_t n) { return stencils_[n].cell[0] % nr; });
  double* s = sigma_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < nr; ++i) {
    for (std::size_t k = 0; k < nphi; ++k) s[k * nr + i] = 0;
    const double area = grid().cell_area(static_cast<int>(i));
    rings_.for_each_reaching(i, [&](std::size_t n, bool) {
      const CylindricalStencil& st = stencils_[n];
      for (int q = 0; q < 4; ++q)
        if (st.cell[q] % nr == i) s[st.cell[q]] += p.m[n] * st.weight[q] / area;
    });
  }
  finish_load();
}

void CylindricalSolver::finish_load() {
  const CylindricalGrid& g = grid();
  double mass = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) mass += sigma_.data()[static_cast<std::size_t>(k) * g.nr + i] * g.cell_area(i);
  mass_ = mass;
  sources_ready_ = false;
  solved_ = false;
}

std::span<const double> CylindricalSolver::accel(int component) const {
  return component == 0 ? std::span<const double>(gr_) : std::span<const double>(gphi_);
}

// Phi and the Cartesian g at points with the deposit's stencil; each cell's (g_r, g_phi) is turned into
// (g_x, g_y) with that cell's angle, which also keeps the sum right across the axis.
void CylindricalSolver::interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  const int nr = grid().nr;
  const std::size_t np = points.size();
  std::size_t bad = np;  // the first point outside: its error is raised after the loop
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : bad)
  for (std::size_t n = 0; n < np; ++n) {
    const auto s = cylindrical_cic_stencil(grid(), points[n].x, points[n].y);
    if (!s) {
      bad = std::min(bad, n);
      continue;
    }
    phi[n] = s->interpolate(phi_.data());
    Vec2 sum;
    for (int q = 0; q < 4; ++q) {
      const std::size_t c = s->cell[q];
      const int k = static_cast<int>(c / nr);
      sum.x += s->weight[q] * (gr_[c] * cos_phi_[k] - gphi_[c] * sin_phi_[k]);
      sum.y += s->weight[q] * (gr_[c] * sin_phi_[k] + gphi_[c] * cos_phi_[k]);
    }
    g[n] = sum;
  }
  if (bad < np)
    throw InputError("point (" + std::to_string(points[bad].x) + ", " + std::to_string(points[bad].y) +
                     ") lies outside the interpolation region r <= r_{nr-1}");
}

}  // namespace diskgrav
