// Per-harmonic line algebra of the cylindrical solver (docs/method.md §2.1, docs/cylindrical-solver.md):
// the flux-balance coefficients, each harmonic's line matrices and their Thomas factors, the sources of
// a line, the residual, and one block-SOR sweep.
//
// Per harmonic m the potential Phi_m(r, z) solves (1/r) d/dr(r dPhi/dr) - m^2/r^2 Phi + d2Phi/dz2 = 0 for
// z > 0 with dPhi/dz = 2 pi sigma_m at z = 0 and Dirichlet values on the side r = R and the top z = zmax.
// Finite volumes on the cells (r_i, z_j): the flux balance of cell (i, j), divided by hr hz hphi, reads
//   a_in_i (P_i - P_{i-1}) + a_out_i (P_i - P_{i+1}) + (m^2 / r_i) P_i + c_i (2 P_j - P_{j-1} - P_{j+1}) = 0
// with a_in_i = r_{i-1/2} / hr^2 (zero at the axis face: the axis carries no flux, which keeps every m
// regular), a_out_i = r_{i+1/2} / hr^2, c_i = r_i / hz^2. It is symmetric positive definite. Ghost cells
// close it: at the bottom (P_0 - P_{-1}) / hz = 2 pi sigma (docs/design.md), at the side and top faces
// P_ghost = 2 P_face - P_inside. So a line j has the tridiagonal matrix T = K_m + dz C with dz = 1 at the
// bottom line, 2 inside, 3 at the top line, and the sources b sit on the bottom and top lines and the
// outer column. The operator is real: the real and imaginary parts of a harmonic are two independent
// real problems with the same matrix, stored interleaved so one Thomas pass solves both.
#pragma once
#include <array>
#include <vector>

#include "diskgrav/fftw.hpp"
#include "diskgrav/multipole_boundary.hpp"

namespace diskgrav {

// Lines: 0 bottom (dz = 1), 1 interior (dz = 2), 2 top (dz = 3).
inline int line_kind(int j, int nz) { return j == 0 ? 0 : j == nz - 1 ? 2 : 1; }

// The coefficients of the flux-balance equations that every harmonic shares, and the Thomas algorithm
// for a line matrix with diagonal diag, sub-diagonal -a_in and super-diagonal -a_out.
struct LineCoefficients {
  explicit LineCoefficients(const CylinderDomain& domain);
  int nr = 0, nz = 0;
  std::vector<double> a_in, a_out, c, inv_r;
  std::vector<double> src;  // b of the bottom line per unit sigma: -c_i * 2 pi hz

  void factorise(const double* diag, double* inv, double* g) const;
  void thomas_solve(const double* inv, const double* g, double* f) const;
};

// One harmonic's line matrices: the diagonal of its radial operator K_m (m^2 / r_i included) and the
// diagonal and Thomas factors of T = K_m + dz C for the bottom, interior and top lines.
struct HarmonicLines {
  HarmonicLines() = default;
  HarmonicLines(const LineCoefficients& coefficients, int m);
  std::vector<double> kdiag;
  std::array<std::vector<double>, 3> diag, inv, g;
};

// Harmonic m's rows of the transformed sources: sigma and the top values ([i] complex), the side values
// ([j] complex).
struct HarmonicSources {
  const double* sigma = nullptr;
  const double* top = nullptr;
  const double* side = nullptr;
};

// Line-sized work space of one thread: f and r (2 nr each), a line matrix's diag, inv and g (nr each).
struct LineScratch {
  explicit LineScratch(int nr = 0) : buffer(7 * static_cast<std::size_t>(nr)), nr(nr) {}
  FftwBuffer buffer;
  int nr = 0;
  double* f() const { return buffer.data(); }
  double* r() const { return buffer.data() + 2 * nr; }
  double* diag() const { return buffer.data() + 4 * nr; }
  double* inv() const { return buffer.data() + 5 * nr; }
  double* g() const { return buffer.data() + 6 * nr; }
};

// Harmonic m's discrete equations A x = b line by line; x holds nz lines of nr (re, im) pairs.
class HarmonicSystem {
 public:
  HarmonicSystem(const LineCoefficients& coefficients, const HarmonicLines& lines, HarmonicSources sources)
      : k_(coefficients), lines_(lines), sources_(sources) {}
  const LineCoefficients& coefficients() const { return k_; }
  const HarmonicLines& lines() const { return lines_; }

  // f = b_j, plus C (x_{j-1} + x_{j+1}) when x is given.
  void line_rhs(int j, const double* x, double* f) const;
  // ||b_j - (A x)_j||^2 of line j; f is scratch.
  double line_residual2(int j, const double* x, double* f) const;
  // ||b - A x||^2; f is scratch.
  double residual2(const double* x, double* f) const;
  // One over-relaxed block-SOR sweep of x; returns ||b - A x||^2 after it when asked (0 otherwise).
  double sweep(double omega, double* x, bool residual, LineScratch& s) const;

 private:
  const LineCoefficients& k_;
  const HarmonicLines& lines_;
  HarmonicSources sources_;
};

}  // namespace diskgrav
