// Distributed Cartesian backend (docs/mpi.md): the same Hockney convolution as CartesianSolver, on a
// slab decomposition by rows over the ranks of an MPI communicator, with FFTW's MPI transforms. Each
// rank owns a contiguous band of physical rows (its cells, in the serial layout a[j*nx + i] restricted
// to those rows); the spectrum lives in FFTW's transposed layout (a band of kx columns per rank, each
// column's 2ny values contiguous) and the kernel multiply happens there, with no transpose back.
//
// Two transforms:
// - fftw-mpi: FFTW's own distributed r2c / c2r of the whole padded 2ny x 2nx grid
//   (FFTW_MPI_TRANSPOSED_OUT / _IN). Its slabs are bands of the padded rows, so the ranks holding the
//   upper, all-zero half own no physical cells, and the zero rows travel through both transposes.
// - half: only the ny physical rows: local r2c rows, fftw_mpi_plan_many_transpose of the ny x (nx + 1)
//   half spectrum, zero padding to 2ny after the transpose, local c2c columns, and back the same way
//   keeping only the ny wanted rows. Half the bytes per transpose; physical rows spread over all ranks.
//
// Density and particles: load_grid takes this rank's rows; deposit and interpolate take the same
// particles / points on every rank (the ownership rule: each rank adds the cloud-in-cell weights that
// land in its own rows; interpolation sums every rank's share of each stencil with one MPI_Allreduce).
// Every member that communicates is collective: call it on every rank of the communicator.
#pragma once
#include <mpi.h>

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/mpi_session.hpp"

namespace diskgrav {

enum class MpiTransform { fftw_mpi, half };
MpiTransform parse_mpi_transform(std::string_view name);  // "fftw-mpi", "half"
std::string_view mpi_transform_name(MpiTransform t);

class MpiCartesianSolver final : public GravitySolver {
 public:
  // Collective. Plans the distributed transforms and computes the kernel spectra by the distributed r2c
  // itself. Throws InputError (on every rank) for an invalid grid, more ranks than the grid has rows,
  // or when the slabs of the ranks sharing a node would not fit in its available memory.
  MpiCartesianSolver(const CartesianGrid& grid, const CartesianOptions& options, MPI_Comm comm,
                     MpiTransform transform = MpiTransform::half);

  // Bytes one of `ranks` ranks holds (the largest slab), checked against available memory.
  static std::size_t memory_bytes(const CartesianGrid& grid, const CartesianOptions& options, int ranks,
                                  MpiTransform transform);

  const CartesianGrid& grid() const { return grid_; }
  int ranks() const { return ranks_; }
  int rank() const { return rank_; }
  // This rank's physical rows [row_begin, row_begin + row_count) and spectral columns.
  int row_begin() const { return row0_; }
  int row_count() const { return rows_; }
  int column_count() const { return nkx_; }
  double setup_seconds() const override { return setup_seconds_; }
  MpiTransform transform() const { return transform_; }

  std::string_view name() const override { return "cartesian"; }
  std::string options() const override;
  Sampling sampling() const override { return kernel_sampling(options_.kernel.kind); }

  std::size_t cell_count() const override { return static_cast<std::size_t>(rows_) * grid_.nx; }
  double kept_radius() const override { return diskgrav::kept_radius(grid_); }
  double cell_size(Vec2 at) const override { return diskgrav::cell_size(grid_, at); }
  Vec2 cell_centre(std::size_t cell) const override;
  double cell_area(std::size_t) const override { return grid_.cell_area(); }

  void load_profile(const DensityField& field) override;
  void load_grid(std::span<const double> sigma) override;  // collective: this rank's rows
  void deposit(const ParticleView& particles) override;    // the same particles on every rank
  double loaded_mass() const override { return mass_; }    // over all ranks

  // Collective. The report's phase times are the slowest rank's.
  const SolveReport& solve() override;
  const SolveReport& solve_accelerations() override;

  std::span<const double> phi() const override { return phi_; }
  std::span<const double> accel(int component) const override;
  std::string_view accel_name(int component) const override { return component == 0 ? "gx" : "gy"; }
  // Collective: the same points on every rank; every rank gets every result.
  void interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const override;

 private:
  std::size_t row_offset(int local_row) const { return static_cast<std::size_t>(local_row) * stride_; }
  void plan_transforms(unsigned flags);
  // Each transform's buffers and plans (within plan_transforms); false if a plan failed.
  bool plan_fftw_mpi(unsigned flags);
  bool plan_half(unsigned flags);
  void compute_kernel_spectra();
  void finish_load();
  // The charge spectrum in the transposed layout (nkx_ columns of 2ny complex values).
  void forward();
  fftw_complex* spectrum() const;
  // Inverse transform of `product` (destroyed); returns the buffer holding this rank's physical rows,
  // stride_ doubles apart, its first row being row0_.
  const double* backward(FftwBuffer& product);
  // This rank's rows into `to`; false if any value is not finite.
  bool extract(const double* rows, std::vector<double>& to) const;
  // The phases' slowest-rank times and the finiteness of every rank's values, agreed on in one
  // MPI_Allreduce; throws SolveError on every rank when any rank saw a non-finite value.
  void agree(SolveReport& report, bool finite, const char* what) const;
  // field (this rank's rows) with the two rows beyond each edge from their owners, into halo.
  void exchange_halo(const std::vector<double>& field, std::vector<double>& halo);

  CartesianGrid grid_;
  CartesianOptions options_;
  MpiTransform transform_;
  Communicator communicator_;
  MPI_Comm comm_;  // communicator_.get()
  int rank_ = 0, ranks_ = 1, threads_ = 1;
  std::size_t stride_ = 0;              // doubles per padded row: 2 (nx + 1)
  int row0_ = 0, rows_ = 0;             // physical rows owned
  int padded_row0_ = 0, padded_rows_ = 0;  // rows of work_ (fftw-mpi: the padded slab; half: rows_)
  int kx0_ = 0, nkx_ = 0;               // spectral columns owned
  std::vector<int> rank_row0_, rank_rows_;  // every rank's physical rows (for the halo exchange)
  FftwBuffer work_;     // this rank's padded rows; fftw-mpi: in place, also the transposed spectrum
  FftwBuffer columns_;  // half: the transposed columns, zero-padded to 2ny (the charge spectrum)
  FftwBuffer product_;  // spectrum times a kernel when the charge spectrum must be kept (force kernels)
  FftwBuffer potential_spectrum_, force_spectrum_x_, force_spectrum_y_;  // one double per spectral value
  FftwPlan r2c_, c2r_;                          // fftw-mpi: the distributed pair; half: local rows
  FftwPlan transpose_out_, transpose_in_;       // half: rows -> columns, columns -> rows
  FftwPlan columns_forward_, columns_backward_; // half: local c2c of the nkx_ columns, length 2ny
  CicRowDeposit deposit_;               // the particles' stencils and rows, kept between deposits
  mutable std::vector<double> sums_;    // interpolate's Phi, gx, gy shares per point (kept)
  std::vector<double> phi_, gx_, gy_;
  std::vector<double> halo_;            // Phi with the halo rows, for the differences
  std::vector<MPI_Request> requests_;   // the halo exchange's (kept, so a solve allocates nothing)
  double mass_ = 0;
  double setup_seconds_ = 0;
  bool solved_ = false;
  SolveReport report_, accel_report_;
};

}  // namespace diskgrav
