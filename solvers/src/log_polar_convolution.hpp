// The log-polar grid's potential (docs/polar-solver.md "Log-polar grid"). Its cells are self-similar:
// the weight of ring j's cell for ring i's target point r_i = r0 q^(i+1/2) is r_i G(j - i, k - l), G the
// kernel weight for a target at radius 1 and a source ring [q^(n-1/2), q^(n+1/2)]. So
//   Phi(i, l) = -r_i sum_{j,k} G(j - i, k - l) sigma(j, k),
// an exact discrete convolution in (ln r, phi): zero-padded to 2 nr in ln r (no wrap-around), periodic
// in phi, done by one real 2D FFT pair with the kernel's spectrum made once. O(N log N).
#pragma once
#include <cstddef>
#include <vector>

#include "diskgrav/fftw.hpp"
#include "diskgrav/polar_grid.hpp"
#include "diskgrav/polar_kernel.hpp"
#include "polar_operator.hpp"

namespace diskgrav {

class LogPolarConvolution final : public PolarOperator {
 public:
  LogPolarConvolution(const PolarGrid& grid, const PolarKernelSpec& kernel, int threads, Planner planner);
  static std::size_t memory_bytes(const PolarGrid& grid);
  void apply(const double* sigma, double* phi, SolveReport& report) override;

 private:
  void plan(Planner planner);
  void make_kernel_spectrum(const PolarKernelSpec& kernel);
  std::size_t padded_cells() const { return static_cast<std::size_t>(grid_.nphi) * padded_; }
  std::size_t spectrum_values() const { return 2 * static_cast<std::size_t>(grid_.nphi) * (padded_ / 2 + 1); }

  PolarGrid grid_;
  int threads_ = 1, padded_ = 0;  // padded_ = 2 nr
  FftwBuffer padded_sigma_;       // [k][p], p < nr sigma, the rest zero
  FftwBuffer spectrum_;           // [k][p] complex, p <= nr
  FftwBuffer kernel_hat_;         // G's spectrum, times 1 / (2 nr nphi)
  FftwBuffer result_;             // [k][p] real, p < nr: sum G sigma
  std::vector<double> rc_;
  FftwPlan forward_, backward_;
};

}  // namespace diskgrav
