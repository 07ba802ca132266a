// Per-harmonic line algebra of the cylindrical solver (see harmonic_lines.hpp for the equations).
#include "harmonic_lines.hpp"

#include <numbers>

namespace diskgrav {

LineCoefficients::LineCoefficients(const CylinderDomain& domain) : nr(domain.plane.nr), nz(domain.nz) {
  const CylindricalGrid& grid = domain.plane;
  const double hr = grid.hr, hz = domain.hz;
  a_in.resize(nr);
  a_out.resize(nr);
  c.resize(nr);
  inv_r.resize(nr);
  src.resize(nr);
  for (int i = 0; i < nr; ++i) {
    a_in[i] = i * hr / (hr * hr);
    a_out[i] = (i + 1) * hr / (hr * hr);
    c[i] = grid.rc(i) / (hz * hz);
    inv_r[i] = 1 / grid.rc(i);
    src[i] = -2 * std::numbers::pi * grid.rc(i) / hz;  // b of the bottom line: -c_i * 2 pi hz sigma
  }
}

// Thomas factors of the line matrix: pivots den_i = diag_i - a_in_i g_{i-1}, stored as inv_i = 1 / den_i
// and g_i = a_out_i / den_i (no super-diagonal in the last row). The matrix is diagonally dominant, so
// no pivoting is needed.
void LineCoefficients::factorise(const double* diag, double* inv, double* g) const {
  for (int i = 0; i < nr; ++i) {
    const double den = diag[i] - (i > 0 ? a_in[i] * g[i - 1] : 0.0);
    inv[i] = 1 / den;
    g[i] = (i + 1 < nr ? a_out[i] : 0.0) * inv[i];
  }
}

// Solves T y = f in place for both interleaved components: y_i = (f_i + a_in_i y_{i-1}) inv_i forward,
// then y_i += g_i y_{i+1} backward.
void LineCoefficients::thomas_solve(const double* inv, const double* g, double* f) const {
  f[0] *= inv[0];
  f[1] *= inv[0];
  for (int i = 1; i < nr; ++i) {
    f[2 * i] = (f[2 * i] + a_in[i] * f[2 * i - 2]) * inv[i];
    f[2 * i + 1] = (f[2 * i + 1] + a_in[i] * f[2 * i - 1]) * inv[i];
  }
  for (int i = nr - 2; i >= 0; --i) {
    f[2 * i] += g[i] * f[2 * i + 2];
    f[2 * i + 1] += g[i] * f[2 * i + 3];
  }
}

// K_m closes the outer column with the side ghost (a_out counted twice), then each kind of line adds
// dz C and is factorised once.
HarmonicLines::HarmonicLines(const LineCoefficients& k, int m) {
  const int nr = k.nr;
  kdiag.resize(nr);
  for (int i = 0; i < nr; ++i) kdiag[i] = k.a_in[i] + k.a_out[i] * (i == nr - 1 ? 2 : 1) + double(m) * m * k.inv_r[i];
  for (int kind = 0; kind < 3; ++kind) {
    diag[kind].resize(nr);
    inv[kind].resize(nr);
    g[kind].resize(nr);
    for (int i = 0; i < nr; ++i) diag[kind][i] = kdiag[i] + (kind + 1) * k.c[i];
    k.factorise(diag[kind].data(), inv[kind].data(), g[kind].data());
  }
}

// f = b_j, the sources of line j: -2 pi r_i sigma_m / hz on the bottom line, 2 c_i Phi_top on the top
// line, 2 a_out Phi_side in the outer column; plus c_i (x_{j-1} + x_{j+1}) when x is given.
void HarmonicSystem::line_rhs(int j, const double* x, double* f) const {
  const int nr = k_.nr, nz = k_.nz;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  const double* below = x && j > 0 ? x + (j - 1) * line : nullptr;
  const double* above = x && j + 1 < nz ? x + (j + 1) * line : nullptr;
  for (int i = 0; i < nr; ++i) {
    double re = 0, im = 0;
    if (below) re += below[2 * i], im += below[2 * i + 1];
    if (above) re += above[2 * i], im += above[2 * i + 1];
    f[2 * i] = k_.c[i] * re;
    f[2 * i + 1] = k_.c[i] * im;
  }
  if (j == 0) {
    const double* s = sources_.sigma;
    for (int i = 0; i < nr; ++i) {
      f[2 * i] += k_.src[i] * s[2 * i];
      f[2 * i + 1] += k_.src[i] * s[2 * i + 1];
    }
  }
  if (j == nz - 1) {
    const double* t = sources_.top;
    for (int i = 0; i < nr; ++i) {
      f[2 * i] += 2 * k_.c[i] * t[2 * i];
      f[2 * i + 1] += 2 * k_.c[i] * t[2 * i + 1];
    }
  }
  const double* side = sources_.side;
  f[line - 2] += 2 * k_.a_out[nr - 1] * side[2 * j];
  f[line - 1] += 2 * k_.a_out[nr - 1] * side[2 * j + 1];
}

double HarmonicSystem::line_residual2(int j, const double* x, double* f) const {
  const int nr = k_.nr;
  const double* xj = x + 2 * static_cast<std::size_t>(nr) * j;
  const double* d = lines_.diag[line_kind(j, k_.nz)].data();
  line_rhs(j, x, f);
  double sum = 0;
  for (int i = 0; i < nr; ++i)
    for (int c = 0; c < 2; ++c) {
      double r = f[2 * i + c] - d[i] * xj[2 * i + c];
      if (i > 0) r += k_.a_in[i] * xj[2 * i - 2 + c];
      if (i + 1 < nr) r += k_.a_out[i] * xj[2 * i + 2 + c];
      sum += r * r;
    }
  return sum;
}

double HarmonicSystem::residual2(const double* x, double* f) const {
  double sum = 0;
  for (int j = 0; j < k_.nz; ++j) sum += line_residual2(j, x, f);
  return sum;
}

// Lines bottom to top: line j is solved exactly (Thomas) for the current values of its neighbours,
// x_j* = T^-1 (b_j + C (x_{j-1} + x_{j+1})), then over-relaxed, x_j += omega (x_j* - x_j). The residual
// is computed one line behind the update (line j - 1 is final once line j is), so it costs no second
// pass over memory.
double HarmonicSystem::sweep(double omega, double* x, bool residual, LineScratch& s) const {
  const int nr = k_.nr, nz = k_.nz;
  const std::size_t line = 2 * static_cast<std::size_t>(nr);
  double* f = s.f();
  double r2 = 0;
  for (int j = 0; j < nz; ++j) {
    const int kind = line_kind(j, nz);
    line_rhs(j, x, f);
    k_.thomas_solve(lines_.inv[kind].data(), lines_.g[kind].data(), f);
    double* xj = x + j * line;
    for (std::size_t n = 0; n < line; ++n) xj[n] += omega * (f[n] - xj[n]);
    if (residual && j > 0) r2 += line_residual2(j - 1, x, s.r());
  }
  if (residual) r2 += line_residual2(nz - 1, x, s.r());
  return r2;
}

}  // namespace diskgrav
