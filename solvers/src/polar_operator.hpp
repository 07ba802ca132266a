// The polar solver's one varying step, sigma -> Phi on the grid's cells, behind one interface: the
// uniform grid's per-harmonic dense radial operator (polar_harmonic_operator.hpp) or the log grid's
// FFT convolution (log_polar_convolution.hpp). Internal to the solver.
#pragma once
#include "diskgrav/solve_report.hpp"

namespace diskgrav {

class PolarOperator {
 public:
  virtual ~PolarOperator() = default;
  // Phi = -sum over cells of sigma_cell times the kernel weight, both a[k*nr + i], on buffers from
  // fftw_malloc (the plans run on them with FFTW's new-array execute); the phases go into report.
  virtual void apply(const double* sigma, double* phi, SolveReport& report) = 0;
};

}  // namespace diskgrav
