// DCT-IV in z and a tridiagonal solve in r per mode: the cylindrical solver's direct method (see the
// header).
#include "direct_harmonic_solve.hpp"

#include <cmath>
#include <numbers>

namespace diskgrav {

namespace {
constexpr double pi = std::numbers::pi;
}

DirectHarmonicSolve::DirectHarmonicSolve(int nr, int nz) : nr_(nr), nz_(nz) {
  twiddle_in_.resize(nz);
  twiddle_out_.resize(nz);
  for (int j = 0; j < nz / 2; ++j) {
    twiddle_in_[2 * j] = std::cos(pi * (4 * j + 1) / (4.0 * nz));
    twiddle_in_[2 * j + 1] = -std::sin(pi * (4 * j + 1) / (4.0 * nz));
    twiddle_out_[2 * j] = std::cos(pi * j / nz);
    twiddle_out_[2 * j + 1] = -std::sin(pi * j / nz);
  }
}

DirectHarmonicSolve::Scratch DirectHarmonicSolve::make_scratch() const {
  Scratch s;
  s.work = FftwBuffer(2 * static_cast<std::size_t>(nr_) * nz_);
  s.columns = FftwBuffer(2 * static_cast<std::size_t>(nr_) * nz_);
  return s;
}

// Without FFTW's buffered solvers, which allocate a buffer on every execution (fftw3.h's
// FFTW_NO_BUFFERING; Rader's and Bluestein's algorithms for large prime factors of nz/2 still do).
void DirectHarmonicSolve::plan(Scratch& s, unsigned flags) const {
  const int n[] = {nz_ / 2};
  s.column_fft = FftwPlan(fftw_plan_many_dft(1, n, 2 * nr_, s.columns.complex(), nullptr, 1, nz_ / 2,
                                             s.columns.complex(), nullptr, 1, nz_ / 2, FFTW_FORWARD,
                                             flags | FFTW_NO_BUFFERING));
}

// X_k = sum_j x_j cos(pi (j + 1/2)(k + 1/2) / n) of every column of s.work (the 2 nr real sequences
// along z), in place, by the standard n/2-point complex FFT: v_j = (x_{2j} + i x_{n-1-2j}) t1_j,
// V = DFT(v), w_k = V_k t2_k, X_{2k} = Re w_k, X_{n-1-2k} = -Im w_k, with t1_j = e^{-i pi (4j + 1) / 4n}
// and t2_k = e^{-i pi k / n}. (FFTW's own REDFT11 allocates a buffer on every execution.)
void DirectHarmonicSolve::dct4(Scratch& s) const {
  const std::size_t cols = 2 * static_cast<std::size_t>(nr_), n = nz_, half = n / 2;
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

// L_z (diagonal 1, 2, .., 2, 3, off-diagonals -1: a Neumann ghost at the bottom face, Dirichlet at the
// top face) has the eigenvectors w_k(j) = cos(pi (j + 1/2)(k + 1/2) / nz) with eigenvalues
// 4 sin^2(pi (k + 1/2) / (2 nz)): the DCT-IV, its own inverse up to nz / 2. Transformed in z, each mode k
// is one tridiagonal system (K_m + lambda_k C) u_k = b_k in r.
void DirectHarmonicSolve::solve(const HarmonicSystem& system, Scratch& s, const LineScratch& lines,
                                double* x) const {
  const int nr = nr_, nz = nz_;
  const LineCoefficients& coef = system.coefficients();
  const std::vector<double>& kdiag = system.lines().kdiag;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  double* w = s.work.data();
  for (int j = 0; j < nz; ++j) system.line_rhs(j, nullptr, w + j * line);
  dct4(s);
  double* diag = lines.diag();
  for (int k = 0; k < nz; ++k) {
    const double sn = std::sin(pi * (k + 0.5) / (2 * nz)), lambda = 4 * sn * sn;
    for (int i = 0; i < nr; ++i) diag[i] = kdiag[i] + lambda * coef.c[i];
    coef.factorise(diag, lines.inv(), lines.g());
    coef.thomas_solve(lines.inv(), lines.g(), w + k * line);
  }
  dct4(s);
  const double scale = 2.0 / nz;
  for (std::size_t n = 0; n < s.work.size(); ++n) x[n] = w[n] * scale;
}

}  // namespace diskgrav
