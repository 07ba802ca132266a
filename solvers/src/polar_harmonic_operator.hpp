// The uniform-r polar grid's potential (docs/polar-solver.md "Uniform grid"): a real FFT in phi, then
// per harmonic m the dense radial operator Phi_m(r_i) = -sum_j K_m(i, j) sigma_m(r_j), where K_m(i, j)
// is the m-th azimuthal coefficient of the kernel weight of ring j's cells for ring i's target; the
// kernels are made once, here. Cost O(nr^2 nphi) per solve, memory nr^2 (nphi/2 + 1) reals.
#pragma once
#include <cstddef>
#include <vector>

#include "diskgrav/fftw.hpp"
#include "diskgrav/polar_grid.hpp"
#include "diskgrav/polar_kernel.hpp"
#include "polar_operator.hpp"

namespace diskgrav {

class PolarHarmonicOperator final : public PolarOperator {
 public:
  PolarHarmonicOperator(const PolarGrid& grid, const PolarKernelSpec& kernel, int threads, Planner planner);
  // The kernels and work arrays (what require_memory checks before allocating).
  static std::size_t memory_bytes(const PolarGrid& grid, int threads);
  void apply(const double* sigma, double* phi, SolveReport& report) override;
  // K_m(i, j), for the tests.
  double kernel(int m, int i, int j) const;

 private:
  void build_kernels(const PolarKernelSpec& kernel);
  void plan(Planner planner);
  void radial_products();

  PolarGrid grid_;
  int threads_ = 1, nharm_ = 0;
  FftwBuffer kernel_;                // K_m(i, j) at [(m nr + i) nr + j]
  FftwBuffer plan_in_, plan_out_;    // the plans' own arrays (a[k*nr + i] and [m][i] complex)
  FftwBuffer sigma_hat_, phi_hat_;   // spectra [m][i] complex
  FftwBuffer split_;                 // per thread: one harmonic's sigma_m as real and imaginary rows
  FftwPlan forward_, backward_;
};

}  // namespace diskgrav
