// The cylinder of the `diskgrav stability` omega and warm-start studies (docs/stability.md).
#pragma once
#include <nlohmann/json.hpp>

#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/fftw.hpp"

namespace diskgrav {

// The cylinder of the omega and warm-start studies: nr x nphi plane cells, hr = radius / nr, and the
// solver's default height (hz = hr, zmax = radius: docs/method.md §2.1, ours), so nz = nr rounded to even.
// The default radius 2 is twice the rim of the `clumps` disk, as in the paper.
struct StudyCylinder {
  int nr = 64, nphi = 128;
  double radius = 2;
  int threads = 1;  // one thread: timings per core (docs/cylindrical-solver.md: this VM's 2 vCPUs ~ 1 core)
  Planner planner = Planner::measure;

  CylindricalGrid grid() const { return {nr, nphi, radius / nr}; }
  CylindricalOptions options() const;  // planner and threads, everything else the solver's default
  // InputError for a non-positive or too small size, radius or thread count.
  void validate() const;
};

// Its configuration: nr, nphi, radius, threads, planner.
nlohmann::json to_json(const StudyCylinder& c);

}  // namespace diskgrav
