// Distributed Cartesian backend: slab decomposition, FFTW-MPI transforms, the multiply in the transposed
// layout (see the header; docs/mpi.md has the decomposition and the measured comparison of the two
// transforms).
#include "diskgrav/mpi_cartesian_solver.hpp"

#include <fftw3-mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "diskgrav/cartesian_differences.hpp"
#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"
#include "diskgrav/mpi_session.hpp"
#include "diskgrav/solver_factory.hpp"

namespace diskgrav {

namespace {
// Padded index p of 0 .. 2n - 1 folded onto the kernel's samples 0 .. n (the periodic extension of
// Hockney's doubled domain, K(p) = K(p - 2n) for p > n), and the sign an odd kernel takes there.
int fold(int p, int n) { return p <= n ? p : 2 * n - p; }
double odd_sign(int p, int n) { return p == 0 || p == n ? 0.0 : p < n ? 1.0 : -1.0; }
}  // namespace

MpiTransform parse_mpi_transform(std::string_view name) {
  if (name == "fftw-mpi") return MpiTransform::fftw_mpi;
  if (name == "half") return MpiTransform::half;
  throw InputError("unknown distributed transform '" + std::string(name) + "' (known: fftw-mpi, half)");
}

std::string_view mpi_transform_name(MpiTransform t) { return t == MpiTransform::half ? "half" : "fftw-mpi"; }

std::size_t MpiCartesianSolver::memory_bytes(const CartesianGrid& g, const CartesianOptions& o, int ranks,
                                             MpiTransform t) {
  const std::size_t nx = g.nx, ny = g.ny, k = std::max(ranks, 1);
  auto share = [k](std::size_t n) { return (n + k - 1) / k; };
  const std::size_t stride = 2 * (nx + 1), columns = 2 * share(nx + 1) * 2 * ny;  // complex columns of 2ny
  const std::size_t rows = t == MpiTransform::half ? share(ny) : share(2 * ny);
  std::size_t doubles = std::max(rows * stride, t == MpiTransform::half ? 0 : columns);
  if (t == MpiTransform::half) doubles += columns;
  doubles += columns / 2 + 3 * share(ny) * nx + 4 * share(ny) * nx;  // potential spectrum, fields, halo
  if (o.accel == AccelMethod::kernel) doubles += columns + columns;
  return doubles * sizeof(double);
}

MpiCartesianSolver::MpiCartesianSolver(const CartesianGrid& grid, const CartesianOptions& options, MPI_Comm comm,
                                       MpiTransform transform)
    : grid_(grid), options_(options), transform_(transform), communicator_(comm), comm_(communicator_.get()) {
  auto t = PhaseClock::now();
  rank_ = mpi_rank(comm_);
  ranks_ = mpi_size(comm_);
  // Every check depends only on arguments that are the same on every rank, so all ranks throw alike.
  grid_.validate();
  (void)parse_kernel(kernel_name(options_.kernel.kind), options_.kernel.softening);  // softening > 0
  if (ranks_ > grid_.ny)
    throw InputError(std::to_string(ranks_) + " ranks are more than the " + std::to_string(grid_.ny) +
                     " rows of the Cartesian grid " + std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) +
                     ": the slab decomposition needs at least one row per rank");
  // The ranks of one node share its memory; nodes may differ, so the verdict is shared.
  const int node_ranks = ranks_on_node(comm_);
  collectively(comm_, [&] {
    require_memory(memory_bytes(grid_, options_, ranks_, transform_) * node_ranks,
                   "the Cartesian grid " + std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) + " in " +
                       std::to_string(node_ranks) + " slabs on this node");
  });
  threads_ = Fftw::resolve_threads(options_.threads);
  stride_ = 2 * (static_cast<std::size_t>(grid_.nx) + 1);
  load_mpi_wisdom(comm_);
  plan_transforms(planner_flags(options_.planner));
  save_mpi_wisdom(comm_, options_.planner);
  compute_kernel_spectra();
  rank_row0_.resize(ranks_);
  rank_rows_.resize(ranks_);
  MPI_Allgather(&row0_, 1, MPI_INT, rank_row0_.data(), 1, MPI_INT, comm_);
  MPI_Allgather(&rows_, 1, MPI_INT, rank_rows_.data(), 1, MPI_INT, comm_);
  const std::size_t cells = cell_count();
  phi_.assign(cells, 0.0);
  gx_.assign(cells, 0.0);
  gy_.assign(cells, 0.0);
  setup_seconds_ = lap_seconds(t);
}

std::string MpiCartesianSolver::options() const {
  std::string s = "kernel=" + std::string(kernel_name(options_.kernel.kind));
  if (options_.kernel.kind == KernelKind::softened) s += " softening=" + std::to_string(options_.kernel.softening);
  s += " accel=" + std::string(accel_method_name(options_.accel)) + " planner=" + std::string(planner_name(options_.planner));
  s += " threads=" + std::to_string(threads_) + " ranks=" + std::to_string(ranks_) +
       " transform=" + std::string(mpi_transform_name(transform_));
  return s;
}

// fftw-mpi: the distributed in-place r2c (TRANSPOSED_OUT) and c2r (TRANSPOSED_IN) of the padded grid;
// its slab of padded rows gives this rank's physical rows. half: the ny x (nx + 1) complex half
// spectrum transposed by FFTW-MPI (pairs of doubles as its elements), with local row and column plans.
void MpiCartesianSolver::plan_transforms(unsigned flags) {
  Fftw::PlannerLock lock(threads_);
  const bool ok = transform_ == MpiTransform::fftw_mpi ? plan_fftw_mpi(flags) : plan_half(flags);
  // Whether every rank has its plans, agreed, so that all throw alike.
  int all_ok = ok, every = 0;
  MPI_Allreduce(&all_ok, &every, 1, MPI_INT, MPI_MIN, comm_);
  if (!every)
    throw InputError("FFTW could not plan the distributed transforms of the padded " + std::to_string(2 * grid_.nx) +
                     " x " + std::to_string(2 * grid_.ny) + " grid (planner 'wisdom-only' without wisdom?)");
}

bool MpiCartesianSolver::plan_fftw_mpi(unsigned flags) {
  const ptrdiff_t nx = grid_.nx, ny = grid_.ny, n0 = 2 * ny, n1 = 2 * nx, ncols = nx + 1;
  ptrdiff_t ln0 = 0, l0 = 0, ln1 = 0, l1 = 0;
  const ptrdiff_t alloc = fftw_mpi_local_size_2d_transposed(n0, ncols, comm_, &ln0, &l0, &ln1, &l1);
  padded_rows_ = static_cast<int>(ln0);
  padded_row0_ = static_cast<int>(l0);
  row0_ = static_cast<int>(std::min(l0, ny));
  rows_ = static_cast<int>(std::min(l0 + ln0, ny)) - row0_;
  kx0_ = static_cast<int>(l1);
  nkx_ = static_cast<int>(ln1);
  work_ = FftwBuffer(2 * static_cast<std::size_t>(alloc));
  if (options_.accel == AccelMethod::kernel) product_ = FftwBuffer(work_.size());
  r2c_ = FftwPlan(fftw_mpi_plan_dft_r2c_2d(n0, n1, work_.data(), work_.complex(), comm_,
                                           flags | FFTW_MPI_TRANSPOSED_OUT));
  c2r_ = FftwPlan(fftw_mpi_plan_dft_c2r_2d(n0, n1, work_.complex(), work_.data(), comm_,
                                           flags | FFTW_MPI_TRANSPOSED_IN));
  return r2c_ && c2r_;
}

bool MpiCartesianSolver::plan_half(unsigned flags) {
  const ptrdiff_t nx = grid_.nx, ny = grid_.ny, n0 = 2 * ny, n1 = 2 * nx, ncols = nx + 1;
  ptrdiff_t ln0 = 0, l0 = 0, ln1 = 0, l1 = 0;
  const bool kernel_accel = options_.accel == AccelMethod::kernel;
  const ptrdiff_t shape[2] = {ny, ncols};
  const ptrdiff_t alloc = fftw_mpi_local_size_many_transposed(2, shape, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                                              comm_, &ln0, &l0, &ln1, &l1);
  row0_ = padded_row0_ = static_cast<int>(l0);
  rows_ = padded_rows_ = static_cast<int>(ln0);
  kx0_ = static_cast<int>(l1);
  nkx_ = static_cast<int>(ln1);
  work_ = FftwBuffer(std::max<std::size_t>(alloc, rows_ * stride_));
  columns_ = FftwBuffer(std::max<std::size_t>(alloc, 2 * static_cast<std::size_t>(nkx_) * n0));
  if (kernel_accel) product_ = FftwBuffer(columns_.size());
  transpose_out_ = FftwPlan(fftw_mpi_plan_many_transpose(ny, ncols, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                                         work_.data(), columns_.data(), comm_, flags));
  transpose_in_ = FftwPlan(fftw_mpi_plan_many_transpose(ncols, ny, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                                        columns_.data(), work_.data(), comm_, flags));
  bool ok = transpose_out_ && transpose_in_;
  const int len_row = static_cast<int>(n1), len_col = static_cast<int>(n0), ncol = static_cast<int>(ncols);
  if (rows_ > 0) {  // a rank without rows or columns plans nothing locally
    r2c_ = FftwPlan(fftw_plan_many_dft_r2c(1, &len_row, rows_, work_.data(), nullptr, 1, static_cast<int>(stride_),
                                           work_.complex(), nullptr, 1, ncol, flags));
    c2r_ = FftwPlan(fftw_plan_many_dft_c2r(1, &len_row, rows_, work_.complex(), nullptr, 1, ncol, work_.data(),
                                           nullptr, 1, static_cast<int>(stride_), flags));
    ok = ok && r2c_ && c2r_;
  }
  if (nkx_ > 0) {
    fftw_complex* c = columns_.complex();
    columns_forward_ = FftwPlan(fftw_plan_many_dft(1, &len_col, nkx_, c, nullptr, 1, len_col, c, nullptr, 1, len_col,
                                                   FFTW_FORWARD, flags));
    columns_backward_ = FftwPlan(fftw_plan_many_dft(1, &len_col, nkx_, c, nullptr, 1, len_col, c, nullptr, 1, len_col,
                                                    FFTW_BACKWARD, flags));
    ok = ok && columns_forward_ && columns_backward_;
  }
  return ok;
}

// The kernel spectra in the transposed layout, by FFTW-MPI's distributed r2c of the padded kernel
// samples itself (the serial REDFT00 shortcut computes the same numbers, but in the serial layout).
// fftw-mpi uses the solve's own plan; half plans one (FFTW_ESTIMATE, once) whose column band is the
// transpose's. The samples carry the scale hx hy / (4 nx ny) and the minus signs of Phi = -q * K and
// g = -q * D, so the solve multiplies by the spectra as they are: real for the even K, imaginary for
// the force kernels (odd in one axis, zero at 0 and at the fold), one double per spectral value.
void MpiCartesianSolver::compute_kernel_spectra() {
  const int nx = grid_.nx, ny = grid_.ny;
  const ptrdiff_t n0 = 2 * ny, n1 = 2 * nx, ncols = nx + 1;
  const double scale = grid_.hx * grid_.hy / (4.0 * nx * ny);
  const GreenKernel kernel(options_.kernel, grid_.hx, grid_.hy);
  FftwBuffer own;
  FftwPlan own_plan;
  FftwBuffer* buffer = &work_;
  const FftwPlan* plan = &r2c_;
  ptrdiff_t ln0 = padded_rows_, l0 = padded_row0_, ln1 = 0, l1 = 0;
  if (transform_ == MpiTransform::half) {
    const ptrdiff_t alloc = fftw_mpi_local_size_2d_transposed(n0, ncols, comm_, &ln0, &l0, &ln1, &l1);
    if (ln1 != nkx_ || l1 != kx0_) throw std::logic_error("FFTW-MPI's r2c and transpose bands of kx differ");
    own = FftwBuffer(2 * static_cast<std::size_t>(alloc));
    Fftw::PlannerLock lock(threads_);
    own_plan = FftwPlan(fftw_mpi_plan_dft_r2c_2d(n0, n1, own.data(), own.complex(), comm_,
                                                 FFTW_ESTIMATE | FFTW_MPI_TRANSPOSED_OUT));
    buffer = &own;
    plan = &own_plan;
  }
  const std::size_t values = static_cast<std::size_t>(nkx_) * n0;
  auto transform = [&](FftwBuffer& out, int part, auto sample) {
    double* d = buffer->data();
    for (ptrdiff_t r = 0; r < ln0; ++r) {
      const int jp = static_cast<int>(l0 + r);
      double* row = d + r * stride_;
      for (int ip = 0; ip < n1; ++ip) row[ip] = sample(ip, jp) * scale;
      row[n1] = row[n1 + 1] = 0;
    }
    fftw_mpi_execute_dft_r2c(plan->get(), d, buffer->complex());
    out = FftwBuffer(values);
    const fftw_complex* c = buffer->complex();
    for (std::size_t n = 0; n < values; ++n) out.data()[n] = c[n][part];
  };
  transform(potential_spectrum_, 0, [&](int ip, int jp) { return -kernel.potential(fold(ip, nx), fold(jp, ny)); });
  if (options_.accel == AccelMethod::kernel) {
    transform(force_spectrum_x_, 1, [&](int ip, int jp) {
      return -odd_sign(ip, nx) * kernel.force(fold(ip, nx), fold(jp, ny)).x;
    });
    transform(force_spectrum_y_, 1, [&](int ip, int jp) {
      return -odd_sign(jp, ny) * kernel.force(fold(ip, nx), fold(jp, ny)).y;
    });
  }
}

Vec2 MpiCartesianSolver::cell_centre(std::size_t cell) const {
  const int i = static_cast<int>(cell % grid_.nx), j = row0_ + static_cast<int>(cell / grid_.nx);
  return {grid_.xc(i), grid_.yc(j)};
}

void MpiCartesianSolver::load_profile(const DensityField& field) {
  double* w = work_.data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 4)
  for (int r = 0; r < rows_; ++r)
    for (int i = 0; i < grid_.nx; ++i) w[row_offset(r) + i] = cartesian_cell_sample(field, grid_, sampling(), i, row0_ + r);
  finish_load();
}

void MpiCartesianSolver::load_grid(std::span<const double> sigma) {
  const std::size_t nx = grid_.nx;
  collectively(comm_, [&] {
    if (sigma.size() != cell_count())
      throw InputError("rank " + std::to_string(rank_) + " was given " + std::to_string(sigma.size()) +
                       " density values for its " + std::to_string(rows_) + " rows of " + std::to_string(nx) + " cells");
    for (std::size_t c = 0; c < sigma.size(); ++c)
      if (!std::isfinite(sigma[c]) || sigma[c] < 0)
        throw InputError("density at cell (j=" + std::to_string(row0_ + c / nx) + ", i=" + std::to_string(c % nx) +
                         ") is " + std::to_string(sigma[c]) + ": must be finite and non-negative");
  });
  for (int r = 0; r < rows_; ++r) std::copy_n(sigma.data() + r * nx, nx, work_.data() + row_offset(r));
  finish_load();
}

// Every rank sees every particle and sums the charges that fall in its own rows, row by row on threads
// in the particles' order (cloud_in_cell.hpp), so each cell's sum is the serial one bit for bit.
void MpiCartesianSolver::deposit(const ParticleView& p) {
  deposit_.prepare(grid_, p, threads_);  // the same checks, and the same error, on every rank
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int r = 0; r < rows_; ++r) deposit_.row(grid_, p, row0_ + r, work_.data() + row_offset(r));
  finish_load();
}

// Zero padding beyond the physical columns and in the padded rows; the mass summed over all ranks.
void MpiCartesianSolver::finish_load() {
  const std::size_t nx = grid_.nx;
  double* w = work_.data();
  double mass = 0;
  for (int r = 0; r < padded_rows_; ++r) {
    double* row = w + row_offset(r);
    if (r < rows_) {
      for (std::size_t i = 0; i < nx; ++i) mass += row[i];
      std::fill(row + nx, row + stride_, 0.0);
    } else {
      std::fill(row, row + stride_, 0.0);
    }
  }
  mass *= grid_.cell_area();
  MPI_Allreduce(&mass, &mass_, 1, MPI_DOUBLE, MPI_SUM, comm_);
  solved_ = false;
}

fftw_complex* MpiCartesianSolver::spectrum() const {
  return transform_ == MpiTransform::fftw_mpi ? work_.complex() : columns_.complex();
}

// half: the transpose leaves column c's ny values at c ny; they move to c 2ny, above them ny zeros (the
// padded rows' spectrum before the column transform). Backwards from the last column, so no column
// overwrites one not yet moved.
void MpiCartesianSolver::forward() {
  if (transform_ == MpiTransform::fftw_mpi) {
    r2c_.execute();
    return;
  }
  if (rows_ > 0) r2c_.execute();
  transpose_out_.execute();
  const std::size_t ny = grid_.ny;
  fftw_complex* c = columns_.complex();
  for (int k = nkx_ - 1; k >= 0; --k) {
    std::memmove(c + 2 * k * ny, c + k * ny, ny * sizeof(fftw_complex));
    std::fill_n(&c[(2 * k + 1) * ny][0], 2 * ny, 0.0);
  }
  if (nkx_ > 0) columns_forward_.execute();
}

// half: after the inverse column transforms only the first ny values of each column (the physical
// rows) are wanted: they are packed to c ny, forwards, and only they travel back through the transpose.
const double* MpiCartesianSolver::backward(FftwBuffer& product) {
  if (transform_ == MpiTransform::fftw_mpi) {
    fftw_mpi_execute_dft_c2r(c2r_.get(), product.complex(), product.data());
    return product.data();
  }
  const std::size_t ny = grid_.ny;
  fftw_complex* c = product.complex();
  if (nkx_ > 0) columns_backward_.execute_dft(c, c);
  for (int k = 1; k < nkx_; ++k) std::memmove(c + k * ny, c + 2 * k * ny, ny * sizeof(fftw_complex));
  fftw_mpi_execute_r2r(transpose_in_.get(), product.data(), work_.data());
  if (rows_ > 0) c2r_.execute();
  return work_.data();
}

bool MpiCartesianSolver::extract(const double* rows, std::vector<double>& to) const {
  const std::size_t nx = grid_.nx;
  bool finite = true;
  for (int r = 0; r < rows_; ++r) {
    const double* src = rows + row_offset(r);
    std::copy_n(src, nx, to.data() + r * nx);
    for (std::size_t i = 0; i < nx; ++i) finite = finite && std::isfinite(src[i]);
  }
  return finite;
}

// One reduction: each phase's slowest rank, and whether any rank saw a non-finite value.
void MpiCartesianSolver::agree(SolveReport& report, bool finite, const char* what) const {
  constexpr std::size_t n = SolveReport::max_phases;
  double values[n + 1];
  for (std::size_t p = 0; p < n; ++p) values[p] = p < report.phases ? report.phase[p].seconds : 0;
  values[n] = finite ? 0 : 1;
  MPI_Allreduce(MPI_IN_PLACE, values, n + 1, MPI_DOUBLE, MPI_MAX, comm_);
  report.seconds = 0;
  for (std::size_t p = 0; p < report.phases; ++p) report.seconds += report.phase[p].seconds = values[p];
  if (values[n] != 0) throw SolveError(std::string("distributed Cartesian solve produced a non-finite ") + what);
}

const SolveReport& MpiCartesianSolver::solve() {
  report_.clear();
  solved_ = false;
  auto t = PhaseClock::now();
  forward();
  report_.add_phase("forward", lap_seconds(t));
  const bool keep = options_.accel == AccelMethod::kernel;
  fftw_complex* z = spectrum();
  fftw_complex* out = keep ? product_.complex() : z;
  const double* k = potential_spectrum_.data();
  const std::size_t values = potential_spectrum_.size();
  for (std::size_t n = 0; n < values; ++n) {
    out[n][0] = z[n][0] * k[n];
    out[n][1] = z[n][1] * k[n];
  }
  report_.add_phase("multiply", lap_seconds(t));
  const double* rows = backward(keep ? product_ : transform_ == MpiTransform::fftw_mpi ? work_ : columns_);
  report_.add_phase("inverse", lap_seconds(t));
  const bool finite = extract(rows, phi_);
  report_.add_phase("extract", lap_seconds(t));
  agree(report_, finite, "potential");
  solved_ = true;
  accel_report_.clear();
  return report_;
}

// The rows within two of this rank's band, received from the ranks that own them (every rank knows
// every band); this rank's own rows copied between. halo then holds rows max(0, row0_ - 2) on.
void MpiCartesianSolver::exchange_halo(const std::vector<double>& field, std::vector<double>& halo) {
  const int nx = grid_.nx, ny = grid_.ny;
  auto wanted = [&](int r, int side) {  // the rows rank r needs below (side 0) or above (side 1) its band
    const int lo = side == 0 ? std::max(0, rank_row0_[r] - 2) : rank_row0_[r] + rank_rows_[r];
    const int hi = side == 0 ? rank_row0_[r] : std::min(ny, rank_row0_[r] + rank_rows_[r] + 2);
    return std::pair{lo, rank_rows_[r] > 0 ? hi : lo};
  };
  const int f0 = std::max(0, row0_ - 2);
  const int f1 = std::min(ny, row0_ + rows_ + 2);
  halo.resize(static_cast<std::size_t>(std::max(0, f1 - f0)) * nx);  // sized once: the band does not change
  std::copy(field.begin(), field.end(), halo.begin() + static_cast<std::ptrdiff_t>(row0_ - f0) * nx);
  std::vector<MPI_Request>& requests = requests_;
  requests.clear();
  for (int r = 0; r < ranks_; ++r) {
    if (r == rank_) continue;
    for (int side = 0; side < 2; ++side) {
      // What I need from r, and what r needs from me: the overlap of a wanted range with a band.
      const auto [lo, hi] = wanted(rank_, side);
      const int a = std::max(lo, rank_row0_[r]), b = std::min(hi, rank_row0_[r] + rank_rows_[r]);
      if (a < b) {
        requests.emplace_back();
        MPI_Irecv(halo.data() + static_cast<std::size_t>(a - f0) * nx, (b - a) * nx, MPI_DOUBLE, r, side, comm_,
                  &requests.back());
      }
      const auto [rlo, rhi] = wanted(r, side);
      const int c = std::max(rlo, row0_), d = std::min(rhi, row0_ + rows_);
      if (c < d) {
        requests.emplace_back();
        MPI_Isend(field.data() + static_cast<std::size_t>(c - row0_) * nx, (d - c) * nx, MPI_DOUBLE, r, side, comm_,
                  &requests.back());
      }
    }
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

const SolveReport& MpiCartesianSolver::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = PhaseClock::now();
  if (options_.accel == AccelMethod::finite_difference) {
    exchange_halo(phi_, halo_);
    accel_report_.add_phase("halo", lap_seconds(t));
    difference_rows(grid_, halo_.data(), std::max(0, row0_ - 2), row0_, row0_ + rows_, gx_.data(), gy_.data(), threads_);
    accel_report_.add_phase("differences", lap_seconds(t));
    agree(accel_report_, true, "acceleration");  // differences of a finite potential are finite
    return accel_report_;
  }
  const fftw_complex* z = spectrum();
  bool finite = true;
  for (int component = 0; component < 2; ++component) {
    const double* k = (component == 0 ? force_spectrum_x_ : force_spectrum_y_).data();
    fftw_complex* out = product_.complex();
    for (std::size_t n = 0; n < force_spectrum_x_.size(); ++n) {  // (re + i im) (i k)
      const double re = z[n][0], im = z[n][1];
      out[n][0] = -im * k[n];
      out[n][1] = re * k[n];
    }
    accel_report_.add_phase(component == 0 ? "multiply-x" : "multiply-y", lap_seconds(t));
    const double* rows = backward(product_);
    accel_report_.add_phase(component == 0 ? "inverse-x" : "inverse-y", lap_seconds(t));
    finite = extract(rows, component == 0 ? gx_ : gy_) && finite;
    accel_report_.add_phase(component == 0 ? "extract-x" : "extract-y", lap_seconds(t));
  }
  agree(accel_report_, finite, "acceleration");
  return accel_report_;
}

std::span<const double> MpiCartesianSolver::accel(int component) const {
  return component == 0 ? std::span<const double>(gx_) : std::span<const double>(gy_);
}

// Each rank adds the stencil terms of its own rows; one MPI_Allreduce sums them for every point.
void MpiCartesianSolver::interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const {
  if (phi.size() != points.size() || g.size() != points.size())
    throw std::invalid_argument("interpolate: output spans differ in length from the points");
  const int nx = grid_.nx;
  const std::size_t n_points = points.size();
  sums_.assign(3 * n_points, 0.0);
  std::size_t bad = n_points;  // no throwing inside the threads: the first outside point, after the loop
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : bad)
  for (std::size_t n = 0; n < n_points; ++n) {
    const auto s = cic_stencil(grid_, points[n].x, points[n].y);
    if (!s) {
      bad = std::min(bad, n);
      continue;
    }
    for (int dj = 0; dj < 2; ++dj) {
      const int r = s->j + dj - row0_;
      if (r < 0 || r >= rows_) continue;
      const std::size_t c = static_cast<std::size_t>(r) * nx + s->i;
      const double w0 = dj ? s->w01() : s->w00(), w1 = dj ? s->w11() : s->w10();
      sums_[3 * n] += w0 * phi_[c] + w1 * phi_[c + 1];
      sums_[3 * n + 1] += w0 * gx_[c] + w1 * gx_[c + 1];
      sums_[3 * n + 2] += w0 * gy_[c] + w1 * gy_[c + 1];
    }
  }
  if (bad < n_points)  // the same points on every rank: every rank throws, before the collective
    throw_point_outside(points[bad]);
  MPI_Allreduce(MPI_IN_PLACE, sums_.data(), static_cast<int>(sums_.size()), MPI_DOUBLE, MPI_SUM, comm_);
  for (std::size_t n = 0; n < n_points; ++n) {
    phi[n] = sums_[3 * n];
    g[n] = {sums_[3 * n + 1], sums_[3 * n + 2]};
  }
}

}  // namespace diskgrav
