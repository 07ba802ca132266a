// The log-polar FFT convolution (see the header): the kernel array and its spectrum once, each solve
// one padded forward transform, a pointwise product and the inverse.
#include "log_polar_convolution.hpp"

#include <algorithm>
#include <cmath>

#include "diskgrav/error.hpp"

namespace diskgrav {

std::size_t LogPolarConvolution::memory_bytes(const PolarGrid& g) {
  const std::size_t padded = 2 * static_cast<std::size_t>(g.nr) * g.nphi;
  const std::size_t spectrum = 2 * static_cast<std::size_t>(g.nphi) * (g.nr + 1);
  return (2 * padded + 2 * spectrum + g.nr) * sizeof(double);
}

LogPolarConvolution::LogPolarConvolution(const PolarGrid& grid, const PolarKernelSpec& kernel, int threads,
                                         Planner planner)
    : grid_(grid), threads_(threads), padded_(2 * grid.nr) {
  padded_sigma_ = FftwBuffer(padded_cells());
  result_ = FftwBuffer(padded_cells());
  spectrum_ = FftwBuffer(spectrum_values());
  kernel_hat_ = FftwBuffer(spectrum_values());
  rc_.resize(grid.nr);
  for (int i = 0; i < grid.nr; ++i) rc_[i] = grid.rc(i);
  plan(planner);
  make_kernel_spectrum(kernel);
}

void LogPolarConvolution::plan(Planner planner) {
  const unsigned flags = planner_flags(planner);
  {
    Fftw::PlannerLock lock(threads_);
    forward_ = FftwPlan(fftw_plan_dft_r2c_2d(grid_.nphi, padded_, padded_sigma_.data(), spectrum_.complex(), flags));
    backward_ = FftwPlan(fftw_plan_dft_c2r_2d(grid_.nphi, padded_, spectrum_.complex(), result_.data(), flags));
  }
  if (!forward_ || !backward_)
    throw InputError("FFTW could not plan the log-polar transforms (planner 'wisdom-only' without wisdom?)");
  Fftw::save_wisdom(planner);
  std::fill_n(padded_sigma_.data(), padded_sigma_.size(), 0.0);  // planning may have written into it
}

// The circular kernel H[e][p] with sum_j H[(i - j) mod 2nr] sigma_j = sum_j G(j - i) sigma_j:
// H[p] = G(-p) for 0 <= p < nr, H[2nr - p] = G(p) for 0 < p < nr, H[nr] = 0; in phi G is even, so
// H[e] = G(e) with e taken both ways round. Its spectrum by the solve's own forward plan.
void LogPolarConvolution::make_kernel_spectrum(const PolarKernelSpec& kernel) {
  const int nr = grid_.nr, nphi = grid_.nphi, np = padded_;
  const double q = grid_.q, hphi = grid_.hphi();
  FftwBuffer h(padded_cells());
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int n = -(nr - 1); n < nr; ++n) {
    const int p = n <= 0 ? -n : np - n;
    for (int e = 0; e <= nphi / 2; ++e) {
      const double w = polar_kernel_weight(kernel, 1.0, std::pow(q, n - 0.5), std::pow(q, n + 0.5), std::pow(q, n),
                                           (e - 0.5) * hphi, (e + 0.5) * hphi);
      h.data()[static_cast<std::size_t>(e) * np + p] = w;
      if (e > 0 && e < nphi / 2) h.data()[static_cast<std::size_t>(nphi - e) * np + p] = w;
    }
  }
  forward_.execute_r2c(h.data(), kernel_hat_.complex());
  const double scale = 1.0 / (static_cast<double>(np) * nphi);
  for (double& v : kernel_hat_.span()) v *= scale;
}

void LogPolarConvolution::apply(const double* sigma, double* phi, SolveReport& report) {
  const int nr = grid_.nr, nphi = grid_.nphi;
  const std::size_t np = padded_;
  auto t = PhaseClock::now();
  for (int k = 0; k < nphi; ++k) std::copy_n(sigma + static_cast<std::size_t>(k) * nr, nr, padded_sigma_.data() + k * np);
  forward_.execute();
  report.add_phase("forward-fft", lap_seconds(t));
  double* s = spectrum_.data();
  const double* g = kernel_hat_.data();
  const std::size_t values = spectrum_.size();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t c = 0; c < values; c += 2) {
    const double re = s[c] * g[c] - s[c + 1] * g[c + 1];
    s[c + 1] = s[c] * g[c + 1] + s[c + 1] * g[c];
    s[c] = re;
  }
  report.add_phase("kernel-product", lap_seconds(t));
  backward_.execute();
  report.add_phase("inverse-fft", lap_seconds(t));
  for (int k = 0; k < nphi; ++k) {
    const double* row = result_.data() + k * np;
    double* out = phi + static_cast<std::size_t>(k) * nr;
    for (int i = 0; i < nr; ++i) out[i] = -rc_[i] * row[i];
  }
  report.add_phase("scale", lap_seconds(t));
}

}  // namespace diskgrav
