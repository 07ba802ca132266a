// Cartesian backend: Hockney's zero-padded FFT convolution (PAPER.md 2.2).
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

#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"

namespace diskgrav {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}
}  // namespace

AccelMethod parse_accel(std::string_view name) {
  if (name == "fd") return AccelMethod::finite_difference;
  if (name == "kernel") return AccelMethod::kernel;
  throw InputError("unknown acceleration method '" + std::string(name) + "' (known: fd, kernel)");
}

std::string_view accel_method_name(AccelMethod m) {
  return m == AccelMethod::kernel ? "kernel" : "fd";
}

std::size_t CartesianSolver::memory_bytes(const CartesianGrid& g, const CartesianOptions& o) {
  const std::size_t nx = g.nx, ny = g.ny;
  const std::size_t work = 2 * ny * 2 * (nx + 1);
  std::size_t doubles = work + (ny + 1) * (nx + 1) + 3 * nx * ny;
  if (o.accel == AccelMethod::kernel) doubles += work + (ny + 1) * (nx - 1) + (ny - 1) * (nx + 1);
  return doubles * sizeof(double);
}

CartesianSolver::CartesianSolver(const CartesianGrid& grid, const CartesianOptions& options)
    : grid_(grid), options_(options) {
  grid_.validate();
  if (options_.kernel.kind == KernelKind::softened &&
      !(options_.kernel.softening > 0 && std::isfinite(options_.kernel.softening)))
    throw InputError("kernel 'softened' needs a positive softening length");
  require_memory(memory_bytes(grid_, options_),
                 "Cartesian grid " + std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) +
                     " with accel=" + std::string(accel_method_name(options_.accel)));
  auto t = Clock::now();
  threads_ = Fftw::resolve_threads(options_.threads);
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  stride_ = 2 * (nx + 1);
  padded_rows_ = 2 * ny;
  work_ = FftwBuffer(padded_rows_ * stride_);
  const bool kernel_accel = options_.accel == AccelMethod::kernel;
  if (kernel_accel) product_ = FftwBuffer(padded_rows_ * stride_);
  double* back = kernel_accel ? product_.data() : work_.data();
  {
    Fftw::PlannerLock lock(threads_);
    const unsigned flags = planner_flags(options_.planner);
    const int Nx = static_cast<int>(2 * nx), Ny = static_cast<int>(padded_rows_);
    forward_ = FftwPlan(fftw_plan_dft_r2c_2d(Ny, Nx, work_.data(), work_.complex(), flags));
    backward_ = FftwPlan(fftw_plan_dft_c2r_2d(Ny, Nx, reinterpret_cast<fftw_complex*>(back), back, flags));
  }
  if (!forward_ || !backward_)
    throw InputError("FFTW could not plan the padded " + std::to_string(2 * nx) + " x " +
                     std::to_string(2 * ny) + " transforms (planner 'wisdom-only' without wisdom?)");
  if (options_.planner != Planner::estimate) Fftw::save_wisdom();
  compute_kernel_spectra();
  phi_.assign(grid_.cells(), 0.0);
  gx_.assign(grid_.cells(), 0.0);
  gy_.assign(grid_.cells(), 0.0);
  setup_seconds_ = seconds_since(t);
}

std::string CartesianSolver::options() const {
  std::string s = "kernel=" + std::string(kernel_name(options_.kernel.kind));
  if (options_.kernel.kind == KernelKind::softened)
    s += " softening=" + std::to_string(options_.kernel.softening);
  s += " accel=" + std::string(accel_method_name(options_.accel));
  s += " planner=" + std::string(planner_name(options_.planner));
  s += " threads=" + std::to_string(threads_);
  return s;
}

// Real-to-real transforms of the kernel samples. Each is done once, so planned with FFTW_ESTIMATE.
// The scale s = hx hy / (Nx Ny) folds the charge q = sigma hx hy and the unnormalised inverse
// transform into the spectrum; the potential spectrum also carries the sign of Phi = -q * K.
void CartesianSolver::compute_kernel_spectra() {
  const int nx = grid_.nx, ny = grid_.ny;
  const double scale = grid_.hx * grid_.hy / (4.0 * nx * ny);
  const GreenKernel kernel(options_.kernel, grid_.hx, grid_.hy);
  auto transform = [&](FftwBuffer& buf, int rows, int cols, fftw_r2r_kind ky, fftw_r2r_kind kx, auto value) {
    buf = FftwBuffer(static_cast<std::size_t>(rows) * cols);
    FftwPlan plan;
    {
      Fftw::PlannerLock lock(threads_);
      plan = FftwPlan(fftw_plan_r2r_2d(rows, cols, buf.data(), buf.data(), ky, kx, FFTW_ESTIMATE));
    }
    double* d = buf.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) d[static_cast<std::size_t>(j) * cols + i] = value(i, j) * scale;
    plan.execute();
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

Vec2 CartesianSolver::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid_.nx), j = static_cast<int>(cell / grid_.nx);
  return {grid_.xc(i), grid_.yc(j)};
}

void CartesianSolver::load_profile(const DensityField& field) {
  const int nx = grid_.nx, ny = grid_.ny;
  const bool average = sampling() == Sampling::cell_average;
  double* w = work_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 4)
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double xa = grid_.x0 + i * grid_.hx, ya = grid_.y0 + j * grid_.hy;
      w[padded(j, i)] = average ? field.cell_average(xa, xa + grid_.hx, ya, ya + grid_.hy)
                                : field.sigma(grid_.xc(i), grid_.yc(j));
    }
  finish_load();
}

void CartesianSolver::load_grid(std::span<const double> sigma) {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  if (sigma.size() != grid_.cells())
    throw InputError("density has " + std::to_string(sigma.size()) + " values, the grid " +
                     std::to_string(nx) + " x " + std::to_string(ny) + " has " +
                     std::to_string(grid_.cells()) + " cells");
  for (std::size_t c = 0; c < sigma.size(); ++c)
    if (!std::isfinite(sigma[c]) || sigma[c] < 0)
      throw InputError("density at cell (j=" + std::to_string(c / nx) + ", i=" + std::to_string(c % nx) +
                       ") is " + std::to_string(sigma[c]) + ": must be finite and non-negative");
  double* w = work_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t j = 0; j < ny; ++j)
    std::copy_n(sigma.data() + j * nx, nx, w + padded(j, 0));
  finish_load();
}

void CartesianSolver::deposit(const ParticleView& p) {
  if (p.x.size() != p.m.size() || p.y.size() != p.m.size())
    throw InputError("particle arrays x, y, m differ in length");
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  double* w = work_.data();
  for (std::size_t j = 0; j < ny; ++j) std::fill_n(w + padded(j, 0), nx, 0.0);
  const double inv_area = 1 / grid_.cell_area();
  for (std::size_t n = 0; n < p.m.size(); ++n) {
    if (!std::isfinite(p.m[n]) || p.m[n] < 0)
      throw InputError("particle " + std::to_string(n) + " has mass " + std::to_string(p.m[n]));
    const auto s = cic_stencil(grid_, p.x[n], p.y[n]);
    if (!s)
      throw SolveError("particle " + std::to_string(n) + " at (" + std::to_string(p.x[n]) + ", " +
                       std::to_string(p.y[n]) + ") deposits mass outside the grid");
    const double q = p.m[n] * inv_area;
    double* c = w + padded(s->j, s->i);
    c[0] += q * s->w00();
    c[1] += q * s->w10();
    c[stride_] += q * s->w01();
    c[stride_ + 1] += q * s->w11();
  }
  finish_load();
}

void CartesianSolver::finish_load() {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  double* w = work_.data();
  double mass = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : mass)
  for (std::size_t j = 0; j < padded_rows_; ++j) {
    double* row = w + padded(j, 0);
    if (j < ny) {
      for (std::size_t i = 0; i < nx; ++i) mass += row[i];
      std::fill(row + nx, row + stride_, 0.0);
    } else {
      std::fill(row, row + stride_, 0.0);
    }
  }
  mass_ = mass * grid_.cell_area();
  solved_ = false;
}

// Half-complex spectrum of the padded grid: rows ky = 0 .. 2ny - 1, columns kx = 0 .. nx. The even
// kernel's spectrum at ky > ny is that at 2ny - ky.
void CartesianSolver::multiply_potential(const double* in, double* out) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  const double* k = potential_spectrum_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t ky = 0; ky < padded_rows_; ++ky) {
    const double* kr = k + (ky <= ny ? ky : padded_rows_ - ky) * (nx + 1);
    const double* a = in + ky * stride_;
    double* b = out + ky * stride_;
    for (std::size_t kx = 0; kx <= nx; ++kx) {
      b[2 * kx] = a[2 * kx] * kr[kx];
      b[2 * kx + 1] = a[2 * kx + 1] * kr[kx];
    }
  }
}

// g^ = i s Y q^, Y the RODFT00 x REDFT00 samples of D (stored scaled by s); the odd axis is shifted by
// one (its samples start at 1) and its spectrum vanishes at 0 and at the fold; at ky > ny the odd-in-y
// spectrum changes sign.
void CartesianSolver::multiply_force(int component, const double* in, double* out) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t ky = 0; ky < padded_rows_; ++ky) {
    const std::size_t kyf = ky <= ny ? ky : padded_rows_ - ky;
    const double* a = in + ky * stride_;
    double* b = out + ky * stride_;
    // c(kx): the stored spectrum of the force kernel on this row, zero where the odd axis vanishes.
    auto c_at = [&](std::size_t kx) -> double {
      if (component == 0)
        return (kx == 0 || kx == nx) ? 0.0 : force_spectrum_x_.data()[kyf * (nx - 1) + kx - 1];
      if (kyf == 0 || kyf == ny) return 0.0;
      const double v = force_spectrum_y_.data()[(kyf - 1) * (nx + 1) + kx];
      return ky <= ny ? v : -v;
    };
    for (std::size_t kx = 0; kx <= nx; ++kx) {
      const double c = c_at(kx);
      // (a_re + i a_im) * (i c)
      b[2 * kx] = -a[2 * kx + 1] * c;
      b[2 * kx + 1] = a[2 * kx] * c;
    }
  }
}

void CartesianSolver::extract(const double* from, std::vector<double>& to, bool& finite) const {
  const std::size_t nx = grid_.nx, ny = grid_.ny;
  bool ok = true;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(&& : ok)
  for (std::size_t j = 0; j < ny; ++j) {
    const double* src = from + padded(j, 0);
    double* dst = to.data() + j * nx;
    for (std::size_t i = 0; i < nx; ++i) {
      dst[i] = src[i];
      ok = ok && std::isfinite(src[i]);
    }
  }
  finite = ok;
}

const SolveReport& CartesianSolver::solve() {
  report_.clear();
  auto t = Clock::now();
  forward_.execute();  // padded charges -> spectrum, in place
  report_.add_phase("forward-fft", seconds_since(t));
  double* back = options_.accel == AccelMethod::kernel ? product_.data() : work_.data();
  multiply_potential(work_.data(), back);
  report_.add_phase("multiply", seconds_since(t));
  backward_.execute();
  report_.add_phase("inverse-fft", seconds_since(t));
  bool finite = true;
  extract(back, phi_, finite);
  report_.add_phase("extract", seconds_since(t));
  if (!finite) throw SolveError("Cartesian solve produced a non-finite potential");
  solved_ = true;
  accel_report_.clear();
  return report_;
}

const SolveReport& CartesianSolver::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = Clock::now();
  bool finite = true;
  if (options_.accel == AccelMethod::finite_difference) {
    differentiate_phi();
    accel_report_.add_phase("differences", seconds_since(t));
  } else {
    for (int c = 0; c < 2; ++c) {
      multiply_force(c, work_.data(), product_.data());
      accel_report_.add_phase(c == 0 ? "multiply-x" : "multiply-y", seconds_since(t));
      backward_.execute();
      accel_report_.add_phase(c == 0 ? "inverse-fft-x" : "inverse-fft-y", seconds_since(t));
      bool ok = true;
      extract(product_.data(), c == 0 ? gx_ : gy_, ok);
      finite = finite && ok;
      accel_report_.add_phase(c == 0 ? "extract-x" : "extract-y", seconds_since(t));
    }
  }
  if (!finite) throw SolveError("Cartesian solve produced a non-finite acceleration");
  return accel_report_;
}

// g = -grad Phi by second-order differences: central inside, one-sided three-point at the edges.
void CartesianSolver::differentiate_phi() {
  const int nx = grid_.nx, ny = grid_.ny;
  const double ax = -0.5 / grid_.hx, ay = -0.5 / grid_.hy;
  const double* f = phi_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int j = 0; j < ny; ++j) {
    const std::size_t r = static_cast<std::size_t>(j) * nx;
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = r + i;
      gx_[c] = ax * (i == 0        ? -3 * f[c] + 4 * f[c + 1] - f[c + 2]
                     : i == nx - 1 ? 3 * f[c] - 4 * f[c - 1] + f[c - 2]
                                   : f[c + 1] - f[c - 1]);
      const std::size_t up = nx, up2 = 2 * static_cast<std::size_t>(nx);
      gy_[c] = ay * (j == 0        ? -3 * f[c] + 4 * f[c + up] - f[c + up2]
                     : j == ny - 1 ? 3 * f[c] - 4 * f[c - up] + f[c - up2]
                                   : f[c + up] - f[c - up]);
    }
  }
}

std::span<const double> CartesianSolver::accel(int component) const {
  return component == 0 ? std::span<const double>(gx_) : std::span<const double>(gy_);
}

void CartesianSolver::interpolate(std::span<const Vec2> points, std::span<double> phi,
                                  std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  for (std::size_t n = 0; n < points.size(); ++n) {
    const auto s = cic_stencil(grid_, points[n].x, points[n].y);
    if (!s)
      throw InputError("point (" + std::to_string(points[n].x) + ", " + std::to_string(points[n].y) +
                       ") lies outside the interpolation region spanned by the outermost cell centres");
    phi[n] = s->interpolate(phi_.data(), grid_.nx);
    g[n] = {s->interpolate(gx_.data(), grid_.nx), s->interpolate(gy_.data(), grid_.nx)};
  }
}

}  // namespace diskgrav
