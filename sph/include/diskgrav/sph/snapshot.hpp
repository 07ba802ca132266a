// SPH snapshots (docs/design.md "Files"): one HDF5 file per output, every particle array as a 1D dataset
// (x, y, vx, vy, m, h, sigma, entropy, the derived fields and accelerations, id), scalars and the run
// state as root attributes (time, step, solver, scene name and the full merged scene text, removal
// tallies, initial budgets), the cylindrical solver's warm state as a dataset, provenance attributes.
// Everything a restart needs; written atomically.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

struct RunState {
  double time = 0;
  std::int64_t step = 0;
  std::int64_t output = 0;  // snapshots written after t = 0 (the last one's number)
  Tally accreted, lost;
  double energy0 = 0, lz0 = 0;  // totals at t = 0, the references of the drift checks
  double rim_clamped_mass = 0, mass_not_placed = 0;
  std::int64_t rim_clamped_count = 0;
  std::int64_t gravity_iterations = 0;  // SOR sweeps summed over all steps
  // The fixed-spin boundary rings (boundary_rings.hpp): the angular momentum and energy the constraint
  // has taken from the forces so far, and the load of the last force pass (its second half kick is
  // the next step's first).
  double boundary_lz = 0, boundary_energy = 0, boundary_torque = 0, boundary_power = 0;
};

struct Snapshot {
  Particles particles;
  RunState state;
  std::string scene_text, scene_name, solver, solver_options;
  std::vector<double> warm_state;  // empty unless the solver keeps one
};

// Writes atomically (nothing under `path` unless complete). threads: for the provenance.
void write_snapshot(const std::filesystem::path& path, const Snapshot& s, int threads);
// Throws InputError naming the file and what is missing.
Snapshot read_snapshot(const std::filesystem::path& path);

}  // namespace diskgrav::sph
