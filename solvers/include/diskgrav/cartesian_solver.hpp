// Cartesian backend: the in-plane potential as the discrete convolution Phi = -q * K on the doubled
// (Hockney zero-padded) grid by FFTW real transforms, equal to direct summation up to round-off
// (docs/method.md §2.2). The solve reads as its steps: forward transform of the padded charges, multiply by
// the kernel spectrum, inverse transform, extract the physical quadrant. The 2D transforms are done as
// row and column passes so that the known-zero half of the rows is never transformed and the column
// transforms, the multiply and the inverse column transforms run block by block in cache.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/green_kernel.hpp"
#include "diskgrav/gravity_solver.hpp"

namespace diskgrav {

enum class AccelMethod {
  finite_difference,  // second-order central differences of Phi (one-sided at the grid edge)
  kernel,             // convolution with the force kernel D = -grad K, sharing the forward transform
};
std::string_view accel_method_name(AccelMethod m);

// Precision of the transforms and the kernel spectrum (Phi and g are returned as double either way).
enum class Precision { double_precision, single_precision };
std::string_view precision_name(Precision p);

struct CartesianOptions {
  KernelSpec kernel;
  // Differences of Phi are second order; force kernels only first order (they miss the force of the
  // density gradient inside each cell, a dipole whose field is O(h) at the cell's own centre).
  AccelMethod accel = AccelMethod::finite_difference;
  int threads = 0;                     // 0: all cores
  Planner planner = Planner::measure;  // FFTW planner for the solve's plans
  // Chooses the solver type in make_cartesian_solver(); BasicCartesianSolver<Real> requires the
  // precision of its Real.
  Precision precision = Precision::double_precision;
};

// Real = double (fftw) or float (fftwf: half the memory and bandwidth, errors near 1e-7).
template <class Real>
class BasicCartesianSolver final : public GravitySolver {
 public:
  static constexpr Precision precision =
      std::is_same_v<Real, float> ? Precision::single_precision : Precision::double_precision;
  // Plans the transforms and computes the kernel spectra once. Throws InputError for an invalid grid,
  // a precision other than Real's, or when the buffers would not fit in the available memory (said
  // before allocating).
  BasicCartesianSolver(const CartesianGrid& grid, const CartesianOptions& options);

  // Bytes the solver will hold for this grid and options (checked against available memory).
  static std::size_t memory_bytes(const CartesianGrid& grid, const CartesianOptions& options);

  const CartesianGrid& grid() const { return grid_; }
  const CartesianOptions& settings() const { return options_; }
  // Seconds spent planning and computing kernel spectra in the constructor, and those two phases
  // ("plans", "kernel-spectrum") on their own.
  double setup_seconds() const override { return setup_report_.seconds; }
  const SolveReport& setup_report() const { return setup_report_; }

  std::string_view name() const override { return "cartesian"; }
  std::string options() const override;
  Sampling sampling() const override { return kernel_sampling(options_.kernel.kind); }

  std::size_t cell_count() const override { return grid_.cells(); }
  double kept_radius() const override { return diskgrav::kept_radius(grid_); }
  double cell_size(Vec2 at) const override { return diskgrav::cell_size(grid_, at); }
  Vec2 cell_centre(std::size_t cell) const override;
  double cell_area(std::size_t) const override { return grid_.cell_area(); }

  void load_profile(const DensityField& field) override;
  void load_grid(std::span<const double> sigma) override;
  // The same from single-precision values: a float32 caller's array read in place, not widened first.
  void load_grid(std::span<const float> sigma);
  void deposit(const ParticleView& particles) override;
  double loaded_mass() const override { return mass_; }

  const SolveReport& solve() override;
  const SolveReport& solve_accelerations() override;

  std::span<const double> phi() const override { return phi_; }
  std::span<const double> accel(int component) const override;
  std::string_view accel_name(int component) const override { return component == 0 ? "gx" : "gy"; }
  void interpolate(std::span<const Vec2> points, std::span<double> phi,
                   std::span<Vec2> g) const override;

 private:
  // Real index of padded cell (j, i) in the in-place r2c layout (row stride 2 (nx + 1)).
  std::size_t padded(std::size_t j, std::size_t i) const { return j * stride_ + i; }
  // Checks and copies a density of any floating type into the padded work array (load_grid).
  template <class In>
  void load_values(std::span<const In> sigma);
  // Zero the padded buffer outside the physical quadrant, then sum the loaded charges.
  void finish_load();
  void plan_transforms();
  void compute_kernel_spectra();
  // Over blocks of columns of the half-complex spectrum of work_, in a per-thread scratch: forward
  // column transforms (when asked), multiply(ky, kx, z) of each value z in place, inverse column
  // transforms, the block written to out.
  template <class Multiply>
  void column_pass(bool transform_forward, Real* out, Multiply multiply) const;
  void potential_columns(Real* out) const;
  void force_columns(int component, Real* out) const;
  void extract(const Real* from, std::vector<double>& to, bool& finite) const;

  CartesianGrid grid_;
  CartesianOptions options_;
  int threads_ = 1;
  CicRowDeposit deposit_;    // the particles' stencils and rows, kept between deposits
  std::size_t stride_ = 0;   // doubles per padded row: 2 (nx + 1)
  std::size_t padded_rows_ = 0;  // 2 ny
  using Buffer = BasicFftwBuffer<Real>;
  using Plan = BasicFftwPlan<Real>;
  using Complex = typename FftwApi<Real>::complex;
  Buffer work_;                // padded charges, then their spectrum (kept for force kernels)
  Buffer product_;             // spectrum times a kernel, transformed back (kernel accel only)
  Buffer potential_spectrum_;  // (ny + 1) x (nx + 1) reals: REDFT00 of the even kernel
  Buffer force_spectrum_x_;    // (ny + 1) x (nx - 1): REDFT00 (y) x RODFT00 (x) of D_x
  Buffer force_spectrum_y_;    // (ny - 1) x (nx + 1): RODFT00 (y) x REDFT00 (x) of D_y
  Plan rows_forward_, rows_backward_;        // r2c / c2r of the ny rows that carry data (pruned)
  Plan columns_forward_, columns_backward_;  // c2c of a block of block_ columns, length 2ny
  Plan tail_forward_, tail_backward_;        // the same for the last, narrower block
  std::size_t block_ = 0;
  Buffer scratch_;  // one contiguous block of columns per thread
  std::vector<double> phi_, gx_, gy_;
  double mass_ = 0;
  bool solved_ = false;
  SolveReport report_, accel_report_, setup_report_;
};

using CartesianSolver = BasicCartesianSolver<double>;
using CartesianSolverSingle = BasicCartesianSolver<float>;
extern template class BasicCartesianSolver<double>;
extern template class BasicCartesianSolver<float>;

// sigma of cell (j, i) as a solver with this sampling sees it: the value at the cell centre or the
// exact cell average (load_profile, and the benchmarks that precompute its density, use this).
double cartesian_cell_sample(const DensityField& field, const CartesianGrid& grid, Sampling sampling, int i, int j);

// The solver of options.precision behind the common interface, and the bytes it will hold.
std::unique_ptr<GravitySolver> make_cartesian_solver(const CartesianGrid& grid, const CartesianOptions& options);
std::size_t cartesian_memory_bytes(const CartesianGrid& grid, const CartesianOptions& options);
// time_fftw_pair (the reference every solve is divided by) in the transforms' precision.
double fftw_pair_seconds(Precision precision, int nx, int ny, Planner planner, int threads, int repeats = 5);

}  // namespace diskgrav
