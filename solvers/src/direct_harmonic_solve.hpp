// The direct method of the cylindrical solver (docs/method.md §2.1, docs/cylindrical-solver.md): one
// harmonic's discrete equations solved exactly by a DCT-IV in z and one tridiagonal solve in r per
// vertical mode.
#pragma once
#include <vector>

#include "diskgrav/fftw.hpp"
#include "harmonic_lines.hpp"

namespace diskgrav {

class DirectHarmonicSolve {
 public:
  // Work space of one thread: the lines and the complex columns of the DCT-IV, with its own plan.
  struct Scratch {
    FftwBuffer work;     // 2 nr nz: nz lines of nr (re, im) pairs, as a harmonic's solution
    FftwBuffer columns;  // 2 nr columns of nz/2 complex values, each column contiguous
    FftwPlan column_fft;
  };

  DirectHarmonicSolve(int nr, int nz);  // nz even
  // The buffers of a Scratch; plan() then plans its column FFT with these FFTW planner flags, under a
  // single-threaded planner lock the caller holds (the z transforms run inside per-harmonic threads).
  Scratch make_scratch() const;
  void plan(Scratch& s, unsigned flags) const;

  // x = A^-1 b of the system (2 nr nz values); the previous x is never read. lines is scratch.
  void solve(const HarmonicSystem& system, Scratch& s, const LineScratch& lines, double* x) const;

 private:
  void dct4(Scratch& s) const;
  int nr_ = 0, nz_ = 0;
  std::vector<double> twiddle_in_, twiddle_out_;  // the DCT-IV's nz/2 complex twiddles t1, t2
};

}  // namespace diskgrav
