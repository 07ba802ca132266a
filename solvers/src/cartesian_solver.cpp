// Cartesian backend: Hockney's zero-padded FFT convolution (docs/method.md §2.2).
//
// The padded grid is Nx x Ny = 2nx x 2ny. Charges sit in the lower-left quadrant, zeros elsewhere; the
// kernel is extended periodically over the doubled domain, K(i) = K(i - Nx) for i > nx, so the cyclic
// convolution equals the free-space sum on the physical quadrant exactly. Because K is real and even,
// its DFT is real and equals the REDFT00 of the (nx + 1) x (ny + 1) samples K(0..nx, 0..ny); the force
// kernels are odd in one axis, so their DFTs are imaginary and come from RODFT00 in that axis.
#include "diskgrav/cartesian_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "diskgrav/cartesian_differences.hpp"
#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"

namespace diskgrav {

std::string_view accel_method_name(AccelMethod m) {
  return m == AccelMethod::kernel ? "kernel" : "fd";
}

std::string_view precision_name(Precision p) {
  return p == Precision::single_precision ? "single" : "double";
}

template <class Real>
std::size_t BasicCartesianSolver<Real>::memory_bytes(const CartesianGrid& g, const CartesianOptions& o) {
  const std::size_t nx = g.nx, ny = g.ny;
  const std::size_t work = 2 * ny * 2 * (nx + 1);
  // Plus the column scratch: at most 16 columns of 2ny complex values per thread.
  const std::size_t scratch = 2 * 16 * 2 * ny * static_cast<std::size_t>(Fftw::resolve_threads(o.threads));
  std::size_t reals = work + (ny + 1) * (nx + 1) + scratch;
  if (o.accel == AccelMethod::kernel) reals += work + (ny + 1) * (nx - 1) + (ny - 1) * (nx + 1);
  // Phi, gx, gy in double; in single precision the kernel spectrum is computed in double first.
  std::size_t bytes = reals * sizeof(Real) + 3 * nx * ny * sizeof(double);
  if constexpr (!std::is_same_v<Real, double>) bytes += (ny + 1) * (nx + 1) * sizeof(double);
  return bytes;
}

template <class Real>
BasicCartesianSolver<Real>::BasicCartesianSolver(const CartesianGrid& grid, const CartesianOptions& options)
    : grid_(grid), options_(options) {
  grid_.validate();
  if (options_.precision != precision)
    throw std::logic_error("BasicCartesianSolver: options ask for another precision");
  if (options_.kernel.kind == KernelKind::softened &&
      !(options_.kernel.softening > 0 && std::isfinite(options_.kernel.softening)))
    throw InputError("kernel 'softened' needs a positive softening length");
  require_memory(memory_bytes(grid_, options_),
                 "Cartesian grid " + std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) +
                     " with accel=" + std::string(accel_method_name(options_.accel)));
  auto t = PhaseClock::now();
  threads_ = Fftw::resolve_threads(options_.threads);
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  stride_ = 2 * (nx + 1);
  padded_rows_ = 2 * ny;
  work_ = Buffer(padded_rows_ * stride_);
  const bool kernel_accel = options_.accel == AccelMethod::kernel;
  if (kernel_accel) product_ = Buffer(padded_rows_ * stride_);
  plan_transforms();
  Fftw::save_wisdom(options_.planner);
  setup_report_.add_phase("plans", lap_seconds(t));
  compute_kernel_spectra();
  phi_.assign(grid_.cells(), 0.0);
  gx_.assign(grid_.cells(), 0.0);
  gy_.assign(grid_.cells(), 0.0);
  setup_report_.add_phase("kernel-spectrum", lap_seconds(t));
}

template <class Real>
std::string BasicCartesianSolver<Real>::options() const {
  std::string s = "kernel=" + std::string(kernel_name(options_.kernel.kind));
  if (options_.kernel.kind == KernelKind::softened)
    s += " softening=" + std::to_string(options_.kernel.softening);
  s += " accel=" + std::string(accel_method_name(options_.accel));
  s += " planner=" + std::string(planner_name(options_.planner));
  s += " precision=" + std::string(precision_name(precision));
  s += " threads=" + std::to_string(threads_);
  return s;
}

// Rows: r2c (forward) and c2r (inverse) of the ny rows that carry charges or are wanted back, as one
// many-transform with FFTW's threads. Columns: blocks of block_ adjacent columns are copied into a
// per-thread contiguous scratch (small enough for the cache), transformed there by single-threaded
// c2c plans of length 2ny, multiplied, transformed back and copied out, OpenMP threads block by block.
template <class Real>
void BasicCartesianSolver<Real>::plan_transforms() {
  const int nx = grid_.nx, ny = grid_.ny;
  const int n_row = 2 * nx, n_col = static_cast<int>(padded_rows_);
  const int ncols = nx + 1;  // complex columns of the half-complex spectrum
  // FFTW's buffered algorithms allocate their buffers at every execution; the solve must not.
  const unsigned flags = planner_flags(options_.planner) | FFTW_NO_BUFFERING;
  // About 512 KiB of columns per block, but at least one 64-byte cache line of each row: narrower
  // blocks (large grids) would fetch whole lines from memory and use part of them.
  const std::size_t per_line = 64 / (2 * sizeof(Real));
  block_ = std::clamp<std::size_t>(512 * 1024 / (2 * sizeof(Real) * n_col), per_line, 16);
  const int width = static_cast<int>(std::min<std::size_t>(block_, ncols));
  const int tail = static_cast<int>(ncols % block_);
  using Api = FftwApi<Real>;
  Complex* w = work_.complex();
  // One scratch block per thread; each slice starts a whole block after the last, so all share the
  // alignment of the planning slice (new-array execution requires it).
  scratch_ = Buffer(2 * block_ * padded_rows_ * static_cast<std::size_t>(threads_));
  Complex* z = scratch_.complex();
  {
    Fftw::PlannerLock lock(threads_);
    rows_forward_ = Plan(Api::plan_many_r2c(1, &n_row, ny, work_.data(), nullptr, 1, static_cast<int>(stride_),
                                            w, nullptr, 1, ncols, flags));
    rows_backward_ = Plan(Api::plan_many_c2r(1, &n_row, ny, w, nullptr, 1, ncols, work_.data(), nullptr, 1,
                                             static_cast<int>(stride_), flags));
  }
  {
    Fftw::PlannerLock lock(1);
    auto columns = [&](int howmany, int sign) {
      return Plan(Api::plan_many_dft(1, &n_col, howmany, z, nullptr, 1, n_col, z, nullptr, 1, n_col, sign, flags));
    };
    if (static_cast<std::size_t>(ncols) >= block_) {
      columns_forward_ = columns(width, FFTW_FORWARD);
      columns_backward_ = columns(width, FFTW_BACKWARD);
    }
    if (tail > 0) {
      tail_forward_ = columns(tail, FFTW_FORWARD);
      tail_backward_ = columns(tail, FFTW_BACKWARD);
    }
  }
  const bool full_ok = static_cast<std::size_t>(ncols) < block_ || (columns_forward_ && columns_backward_);
  const bool tail_ok = tail == 0 || (tail_forward_ && tail_backward_);
  if (!rows_forward_ || !rows_backward_ || !full_ok || !tail_ok)
    throw InputError("FFTW could not plan the padded " + std::to_string(2 * nx) + " x " + std::to_string(2 * ny) +
                     " transforms (planner 'wisdom-only' without wisdom?)");
  if (product_.size() && Api::alignment_of(product_.data()) != Api::alignment_of(work_.data()))
    throw std::logic_error("FFTW buffers differ in alignment");
}

// Real-to-real transforms of the kernel samples. Each is done once, so planned with FFTW_ESTIMATE.
// The scale s = hx hy / (Nx Ny) folds the charge q = sigma hx hy and the unnormalised inverse
// transform into the spectrum; the potential spectrum also carries the sign of Phi = -q * K. They are
// computed in double in any precision, then stored in Real.
template <class Real>
void BasicCartesianSolver<Real>::compute_kernel_spectra() {
  const int nx = grid_.nx, ny = grid_.ny;
  const double scale = grid_.hx * grid_.hy / (4.0 * nx * ny);
  const GreenKernel kernel(options_.kernel, grid_.hx, grid_.hy);
  auto transform = [&](Buffer& buf, int rows, int cols, fftw_r2r_kind ky, fftw_r2r_kind kx, auto value) {
    const std::size_t count = static_cast<std::size_t>(rows) * cols;
    FftwBuffer spectrum(count);
    FftwPlan plan;
    {
      Fftw::PlannerLock lock(threads_);
      plan = FftwPlan(fftw_plan_r2r_2d(rows, cols, spectrum.data(), spectrum.data(), ky, kx, FFTW_ESTIMATE));
    }
    double* d = spectrum.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) d[static_cast<std::size_t>(j) * cols + i] = value(i, j) * scale;
    plan.execute();
    if constexpr (std::is_same_v<Real, double>) {
      buf = std::move(spectrum);
    } else {
      buf = Buffer(count);
      std::copy_n(d, count, buf.data());
    }
  };
  transform(potential_spectrum_, ny + 1, nx + 1, FFTW_REDFT00, FFTW_REDFT00,
            [&](int i, int j) { return -kernel.potential(i, j); });
  if (options_.accel != AccelMethod::kernel) return;
  // D_x is odd in x: samples i = 1 .. nx - 1 (zero at 0 and at the fold nx), even in y: j = 0 .. ny.
  transform(force_spectrum_x_, ny + 1, nx - 1, FFTW_REDFT00, FFTW_RODFT00,
            [&](int i, int j) { return kernel.force(i + 1, j).x; });
  transform(force_spectrum_y_, ny - 1, nx + 1, FFTW_RODFT00, FFTW_REDFT00,
            [&](int i, int j) { return kernel.force(i, j + 1).y; });
}

template <class Real>
Vec2 BasicCartesianSolver<Real>::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid_.nx), j = static_cast<int>(cell / grid_.nx);
  return {grid_.xc(i), grid_.yc(j)};
}

template <class Real>
void BasicCartesianSolver<Real>::load_profile(const DensityField& field) {
  const int nx = grid_.nx, ny = grid_.ny;
  Real* w = work_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 4)
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) w[padded(j, i)] = cartesian_cell_sample(field, grid_, sampling(), i, j);
  finish_load();
}

template <class Real>
template <class In>
void BasicCartesianSolver<Real>::load_values(std::span<const In> sigma) {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  if (sigma.size() != grid_.cells())
    throw InputError("density has " + std::to_string(sigma.size()) + " values, the grid " +
                     std::to_string(nx) + " x " + std::to_string(ny) + " has " +
                     std::to_string(grid_.cells()) + " cells");
  for (std::size_t c = 0; c < sigma.size(); ++c)
    if (!std::isfinite(sigma[c]) || sigma[c] < 0)
      throw InputError("density at cell (j=" + std::to_string(c / nx) + ", i=" + std::to_string(c % nx) +
                       ") is " + std::to_string(sigma[c]) + ": must be finite and non-negative");
  Real* w = work_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t j = 0; j < ny; ++j)
    std::copy_n(sigma.data() + j * nx, nx, w + padded(j, 0));
  finish_load();
}

template <class Real>
void BasicCartesianSolver<Real>::load_grid(std::span<const double> sigma) {
  load_values(sigma);
}

template <class Real>
void BasicCartesianSolver<Real>::load_grid(std::span<const float> sigma) {
  load_values(sigma);
}

template <class Real>
void BasicCartesianSolver<Real>::deposit(const ParticleView& p) {
  deposit_.prepare(grid_, p, threads_);
  // Row by row on threads, each cell's charges added in particle order (cloud_in_cell.hpp).
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int j = 0; j < grid_.ny; ++j) deposit_.row(grid_, p, j, work_.data() + padded(j, 0));
  finish_load();
}

template <class Real>
void BasicCartesianSolver<Real>::finish_load() {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  Real* w = work_.data();
  double mass = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : mass)
  for (std::size_t j = 0; j < padded_rows_; ++j) {
    Real* row = w + padded(j, 0);
    if (j < ny) {
      for (std::size_t i = 0; i < nx; ++i) mass += row[i];
      std::fill(row + nx, row + stride_, Real(0));
    } else {
      std::fill(row, row + stride_, Real(0));
    }
  }
  mass_ = mass * grid_.cell_area();
  solved_ = false;
}

template <class Real>
template <class Multiply>
void BasicCartesianSolver<Real>::column_pass(bool transform_forward, Real* out, Multiply multiply) const {
  const std::size_t ncols = grid_.nx + 1, rows = padded_rows_, ny = grid_.ny, blocks = (ncols + block_ - 1) / block_;
  // The charge spectrum is needed again by the force kernels: then it goes back into work_.
  const bool keep_spectrum = transform_forward && options_.accel == AccelMethod::kernel;
  Real* w = work_.data();
  // Dynamic: a thread slowed by another process on its core must not hold the others up.
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t c0 = b * block_, width = std::min(block_, ncols - c0);
    const bool tail = width < block_;
    Real* z = scratch_.data() + 2 * block_ * rows * static_cast<std::size_t>(omp_get_thread_num());
    // Column c of the block is z[2 (c rows + ky)]: gather the block from the half-complex rows. Before
    // the forward column transform the upper ny rows are the zero padding: written, not read.
    const std::size_t gathered = transform_forward ? ny : rows;
    for (std::size_t ky = 0; ky < gathered; ++ky)
      for (std::size_t c = 0; c < width; ++c) {
        z[2 * (c * rows + ky)] = w[2 * (ky * ncols + c0 + c)];
        z[2 * (c * rows + ky) + 1] = w[2 * (ky * ncols + c0 + c) + 1];
      }
    for (std::size_t c = 0; c < width; ++c) std::fill_n(z + 2 * (c * rows + gathered), 2 * (rows - gathered), Real(0));
    Complex* zc = reinterpret_cast<Complex*>(z);
    if (transform_forward) (tail ? tail_forward_ : columns_forward_).execute_dft(zc, zc);
    if (keep_spectrum)
      for (std::size_t ky = 0; ky < rows; ++ky)
        for (std::size_t c = 0; c < width; ++c) {
          w[2 * (ky * ncols + c0 + c)] = z[2 * (c * rows + ky)];
          w[2 * (ky * ncols + c0 + c) + 1] = z[2 * (c * rows + ky) + 1];
        }
    for (std::size_t c = 0; c < width; ++c)
      for (std::size_t ky = 0; ky < rows; ++ky) multiply(ky, c0 + c, z + 2 * (c * rows + ky));
    (tail ? tail_backward_ : columns_backward_).execute_dft(zc, zc);
    // Only the ny rows the inverse row pass transforms are wanted back (rows 0 .. ny - 1).
    for (std::size_t ky = 0; ky < ny; ++ky)
      for (std::size_t c = 0; c < width; ++c) {
        out[2 * (ky * ncols + c0 + c)] = z[2 * (c * rows + ky)];
        out[2 * (ky * ncols + c0 + c) + 1] = z[2 * (c * rows + ky) + 1];
      }
  }
}

// Half-complex spectrum of the padded grid: rows ky = 0 .. 2ny - 1, columns kx = 0 .. nx. The even
// kernel's spectrum at ky > ny is that at 2ny - ky.
template <class Real>
void BasicCartesianSolver<Real>::potential_columns(Real* out) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  const Real* k = potential_spectrum_.data();
  column_pass(true, out, [&](std::size_t ky, std::size_t kx, Real* z) {
    const Real f = k[(ky <= ny ? ky : padded_rows_ - ky) * (nx + 1) + kx];
    z[0] *= f;
    z[1] *= f;
  });
}

// g^ = i s Y q^, Y the RODFT00 x REDFT00 samples of D (stored scaled by s); the odd axis is shifted by
// one (its samples start at 1) and its spectrum vanishes at 0 and at the fold; at ky > ny the odd-in-y
// spectrum changes sign.
template <class Real>
void BasicCartesianSolver<Real>::force_columns(int component, Real* out) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  const Real* fx = force_spectrum_x_.data();
  const Real* fy = force_spectrum_y_.data();
  column_pass(false, out, [&](std::size_t ky, std::size_t kx, Real* z) {
    const std::size_t kyf = ky <= ny ? ky : padded_rows_ - ky;
    Real c = 0;
    if (component == 0) {
      if (kx != 0 && kx != nx) c = fx[kyf * (nx - 1) + kx - 1];
    } else if (kyf != 0 && kyf != ny) {
      c = fy[(kyf - 1) * (nx + 1) + kx];
      if (ky > ny) c = -c;
    }
    // (re + i im) * (i c)
    const Real re = z[0], im = z[1];
    z[0] = -im * c;
    z[1] = re * c;
  });
}

template <class Real>
void BasicCartesianSolver<Real>::extract(const Real* from, std::vector<double>& to, bool& finite) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  bool ok = true;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(&& : ok)
  for (std::size_t j = 0; j < ny; ++j) {
    const Real* src = from + padded(j, 0);
    double* dst = to.data() + j * nx;
    for (std::size_t i = 0; i < nx; ++i) {
      dst[i] = src[i];
      ok = ok && std::isfinite(src[i]);
    }
  }
  finite = ok;
}

template <class Real>
const SolveReport& BasicCartesianSolver<Real>::solve() {
  report_.clear();
  auto t = PhaseClock::now();
  // Force kernels need the charge spectrum again: then the product goes to a second buffer.
  Real* out = options_.accel == AccelMethod::kernel ? product_.data() : work_.data();
  rows_forward_.execute();  // the ny charge rows; the other ny rows are zero and stay zero
  report_.add_phase("forward-rows", lap_seconds(t));
  potential_columns(out);   // column transforms, multiply, inverse column transforms, in cache
  report_.add_phase("columns-multiply", lap_seconds(t));
  rows_backward_.execute_c2r(reinterpret_cast<Complex*>(out), out);  // only the ny wanted rows
  report_.add_phase("inverse-rows", lap_seconds(t));
  bool finite = true;
  extract(out, phi_, finite);
  report_.add_phase("extract", lap_seconds(t));
  if (!finite) throw SolveError("Cartesian solve produced a non-finite potential");
  solved_ = true;
  accel_report_.clear();
  return report_;
}

template <class Real>
const SolveReport& BasicCartesianSolver<Real>::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = PhaseClock::now();
  bool finite = true;
  if (options_.accel == AccelMethod::finite_difference) {
    difference_rows(grid_, phi_.data(), 0, 0, grid_.ny, gx_.data(), gy_.data(), threads_);
    accel_report_.add_phase("differences", lap_seconds(t));
  } else {
    Real* out = product_.data();
    for (int c = 0; c < 2; ++c) {
      force_columns(c, out);
      accel_report_.add_phase(c == 0 ? "columns-multiply-x" : "columns-multiply-y", lap_seconds(t));
      rows_backward_.execute_c2r(reinterpret_cast<Complex*>(out), out);
      accel_report_.add_phase(c == 0 ? "inverse-rows-x" : "inverse-rows-y", lap_seconds(t));
      bool ok = true;
      extract(out, c == 0 ? gx_ : gy_, ok);
      finite = finite && ok;
      accel_report_.add_phase(c == 0 ? "extract-x" : "extract-y", lap_seconds(t));
    }
  }
  if (!finite) throw SolveError("Cartesian solve produced a non-finite acceleration");
  return accel_report_;
}

template <class Real>
std::span<const double> BasicCartesianSolver<Real>::accel(int component) const {
  return component == 0 ? std::span<const double>(gx_) : std::span<const double>(gy_);
}

template <class Real>
void BasicCartesianSolver<Real>::interpolate(std::span<const Vec2> points, std::span<double> phi,
                                  std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  const std::size_t np = points.size();
  std::size_t bad = np;  // the first point outside: its error is raised after the loop
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : bad)
  for (std::size_t n = 0; n < np; ++n) {
    const auto s = cic_stencil(grid_, points[n].x, points[n].y);
    if (!s) {
      bad = std::min(bad, n);
      continue;
    }
    phi[n] = s->interpolate(phi_.data(), grid_.nx);
    g[n] = {s->interpolate(gx_.data(), grid_.nx), s->interpolate(gy_.data(), grid_.nx)};
  }
  if (bad < np) throw_point_outside(points[bad]);
}

std::unique_ptr<GravitySolver> make_cartesian_solver(const CartesianGrid& grid, const CartesianOptions& options) {
  if (options.precision == Precision::single_precision)
    return std::make_unique<CartesianSolverSingle>(grid, options);
  return std::make_unique<CartesianSolver>(grid, options);
}

double cartesian_cell_sample(const DensityField& field, const CartesianGrid& g, Sampling sampling, int i, int j) {
  if (sampling == Sampling::point) return field.sigma(g.xc(i), g.yc(j));
  const double xa = g.x0 + i * g.hx, ya = g.y0 + j * g.hy;
  return field.cell_average(xa, xa + g.hx, ya, ya + g.hy);
}

double fftw_pair_seconds(Precision precision, int nx, int ny, Planner planner, int threads, int repeats) {
  return precision == Precision::single_precision ? time_fftw_pair<float>(nx, ny, planner, threads, repeats)
                                                  : time_fftw_pair<double>(nx, ny, planner, threads, repeats);
}

std::size_t cartesian_memory_bytes(const CartesianGrid& grid, const CartesianOptions& options) {
  return options.precision == Precision::single_precision ? CartesianSolverSingle::memory_bytes(grid, options)
                                                          : CartesianSolver::memory_bytes(grid, options);
}

template class BasicCartesianSolver<double>;
template class BasicCartesianSolver<float>;

}  // namespace diskgrav
