// The uniform-r polar grid's per-harmonic radial operator (see the header): the kernels made once by
// quadrature and an FFT in phi, each solve an angular FFT, nphi/2 + 1 dense products and the inverse.
#include "polar_harmonic_operator.hpp"

#include <omp.h>

#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav {

std::size_t PolarHarmonicOperator::memory_bytes(const PolarGrid& g, int threads) {
  const std::size_t nr = g.nr, nphi = g.nphi, nharm = nphi / 2 + 1, t = threads;
  const std::size_t kernels = nharm * nr * nr;
  const std::size_t spectra = 3 * 2 * nr * nharm + nr * nphi;
  const std::size_t setup = t * nr * (nphi + 2 * nharm);  // build_kernels' rows, freed after
  return (kernels + spectra + t * 2 * nr + setup) * sizeof(double);
}

PolarHarmonicOperator::PolarHarmonicOperator(const PolarGrid& grid, const PolarKernelSpec& kernel, int threads,
                                             Planner planner)
    : grid_(grid), threads_(threads), nharm_(grid.nphi / 2 + 1) {
  const std::size_t nr = grid.nr, spectrum = 2 * nr * nharm_;
  kernel_ = FftwBuffer(nharm_ * nr * nr);
  plan_in_ = FftwBuffer(grid.cells());
  plan_out_ = FftwBuffer(spectrum);
  sigma_hat_ = FftwBuffer(spectrum);
  phi_hat_ = FftwBuffer(spectrum);
  split_ = FftwBuffer(static_cast<std::size_t>(threads_) * 2 * nr);
  build_kernels(kernel);
  plan(planner);
}

// K(i, j, d), the weight of ring j's cell d cells away in angle for ring i's target, is even in d;
// its real FFT over d gives K_m(i, j) (real). One target ring per task, each thread with its rows.
void PolarHarmonicOperator::build_kernels(const PolarKernelSpec& kernel) {
  const int nr = grid_.nr, nphi = grid_.nphi;
  const double hphi = grid_.hphi();
  std::vector<FftwBuffer> rows(threads_), spectra(threads_);
  for (int t = 0; t < threads_; ++t) {
    rows[t] = FftwBuffer(static_cast<std::size_t>(nr) * nphi);
    spectra[t] = FftwBuffer(2 * static_cast<std::size_t>(nr) * nharm_);
  }
  FftwPlan transform;
  {
    Fftw::PlannerLock lock(1);
    const int n[] = {nphi};
    transform = FftwPlan(fftw_plan_many_dft_r2c(1, n, nr, rows[0].data(), nullptr, 1, nphi, spectra[0].complex(),
                                                nullptr, 1, nharm_, FFTW_ESTIMATE));
  }
  if (!transform) throw InputError("FFTW could not plan the polar kernel transform");
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int i = 0; i < nr; ++i) {
    const int t = omp_get_thread_num();
    double* row = rows[t].data();
    for (int j = 0; j < nr; ++j)
      for (int d = 0; d <= nphi / 2; ++d) {
        const double w = polar_kernel_weight(kernel, grid_.rc(i), grid_.edge(j), grid_.edge(j + 1), grid_.rc(j),
                                             (d - 0.5) * hphi, (d + 0.5) * hphi);
        row[static_cast<std::size_t>(j) * nphi + d] = w;
        if (d > 0 && d < nphi / 2) row[static_cast<std::size_t>(j) * nphi + nphi - d] = w;
      }
    transform.execute_r2c(row, spectra[t].complex());
    const double* s = spectra[t].data();
    for (int m = 0; m < nharm_; ++m)
      for (int j = 0; j < nr; ++j)
        kernel_.data()[(static_cast<std::size_t>(m) * nr + i) * nr + j] = s[2 * (static_cast<std::size_t>(j) * nharm_ + m)];
  }
}

void PolarHarmonicOperator::plan(Planner planner) {
  const int nr = grid_.nr;
  const unsigned flags = planner_flags(planner);
  {
    Fftw::PlannerLock lock(threads_);
    const int n[] = {grid_.nphi};
    forward_ = FftwPlan(
        fftw_plan_many_dft_r2c(1, n, nr, plan_in_.data(), nullptr, nr, 1, plan_out_.complex(), nullptr, nr, 1, flags));
    backward_ = FftwPlan(
        fftw_plan_many_dft_c2r(1, n, nr, plan_out_.complex(), nullptr, nr, 1, plan_in_.data(), nullptr, nr, 1, flags));
  }
  if (!forward_ || !backward_)
    throw InputError("FFTW could not plan the polar transforms (planner 'wisdom-only' without wisdom?)");
  Fftw::save_wisdom(planner);
}

double PolarHarmonicOperator::kernel(int m, int i, int j) const {
  return kernel_.data()[(static_cast<std::size_t>(m) * grid_.nr + i) * grid_.nr + j];
}

// phi_hat_m(i) = -(1 / nphi) sum_j K_m(i, j) sigma_hat_m(j): the 1 / nphi of the inverse FFT folded
// in. sigma_m is split into real and imaginary rows so that the sums over j vectorise.
void PolarHarmonicOperator::radial_products() {
  const std::size_t nr = grid_.nr;
  const double scale = -1.0 / grid_.nphi;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int m = 0; m < nharm_; ++m) {
    double* re = split_.data() + static_cast<std::size_t>(omp_get_thread_num()) * 2 * nr;
    double* im = re + nr;
    const double* s = sigma_hat_.data() + 2 * nr * m;
    for (std::size_t j = 0; j < nr; ++j) re[j] = s[2 * j], im[j] = s[2 * j + 1];
    double* out = phi_hat_.data() + 2 * nr * m;
    for (std::size_t i = 0; i < nr; ++i) {
      const double* k = kernel_.data() + (m * nr + i) * nr;
      double ar = 0, ai = 0;
#pragma omp simd reduction(+ : ar, ai)
      for (std::size_t j = 0; j < nr; ++j) {
        ar += k[j] * re[j];
        ai += k[j] * im[j];
      }
      out[2 * i] = scale * ar;
      out[2 * i + 1] = scale * ai;
    }
  }
}

void PolarHarmonicOperator::apply(const double* sigma, double* phi, SolveReport& report) {
  auto t = PhaseClock::now();
  // An out-of-place r2c leaves its input alone.
  forward_.execute_r2c(const_cast<double*>(sigma), sigma_hat_.complex());
  report.add_phase("angular-fft", lap_seconds(t));
  radial_products();
  report.add_phase("radial-products", lap_seconds(t));
  backward_.execute_c2r(phi_hat_.complex(), phi);
  report.add_phase("inverse-fft", lap_seconds(t));
}

}  // namespace diskgrav
