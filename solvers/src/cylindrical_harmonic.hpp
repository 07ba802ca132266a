// One angular harmonic of the cylindrical solver and a thread's work space, shared by the solver's
// source files (cylindrical_solver.cpp, cylindrical_harmonics.cpp).
#pragma once
#include <cstdio>
#include <string>

#include "direct_harmonic_solve.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "harmonic_lines.hpp"

namespace diskgrav {

// One angular harmonic m: its line matrices, omega, and its solution, which is the warm state. Each
// harmonic owns its data, so a distributed run can hand harmonics to ranks.
struct CylindricalSolver::Harmonic {
  int m = 0;
  double omega = 1, optimal_omega = 1, rho_jacobi = 0;
  double source_norm2 = 0;    // ||b_m||^2
  double residual_norm2 = 0;  // ||b_m - A x_m||^2 after the last solve
  HarmonicLines lines;
  FftwBuffer x;  // nz lines of nr (re, im) pairs
  HarmonicStatus status;
};

// Work space of one thread: the direct method's lines and DCT-IV columns, and line-sized buffers.
struct CylindricalSolver::Scratch {
  DirectHarmonicSolve::Scratch direct;
  LineScratch lines;
};

// A number in a message: three significant digits.
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace diskgrav
