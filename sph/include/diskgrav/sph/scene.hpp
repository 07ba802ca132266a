// SPH scenes: TOML files with sections and units (scenes/default.toml, compiled in), every key of which
// a scene file or a `--set key=value` may override. A key that the default lacks, a value of the wrong
// type or out of range is an InputError naming it, raised before any work.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/solver_factory.hpp"
#include "diskgrav/sph/hydro.hpp"

namespace diskgrav::sph {

// The held boundary rings (sph.boundary_spin): free to turn, or fixed at their initial rotation.
enum class BoundarySpin { free, fixed };

// One typed struct per TOML section, each read and checked once (scene.cpp); choices are enums.
struct DiskSection {
  double mass = 0, radius = 0, central_mass = 0, gamma = 0, temperature = 0, temperature_radius = 0,
         temperature_exponent = 1, inner_taper = 0;
};
struct RingsSection {
  double amplitude = 0, width = 0;
  std::vector<double> centres;
  bool balanced = true;
};
struct WaveSection {
  double amplitude = 0, wavelength = 0, centre = 0, extent = 0, fit_start = 0, fit_end = 0;
};
struct ParticlesSection {
  std::int64_t count = 0, seed = 0, glass_steps = 0;
};
struct SphSection {
  // eta, alpha, the viscosity switches and integral_gradients, with gamma from [disk]; checked by
  // HydroParams::validate.
  HydroParams hydro;
  double courant = 0, force_factor = 0, accretion_radius = 0, inner_boundary = 0, outer_boundary = 0;
  BoundarySpin boundary_spin = BoundarySpin::free;
};
struct GravitySection {
  // The grid solver (the factory's config: grid, kernel, planner, threads, the cylinder's budget or
  // tolerance mode); empty for solver = "none", no self-gravity.
  std::optional<SolverConfig> solver;
  std::string_view solver_name() const { return solver ? solver_kind_name(solver->kind) : "none"; }
};
struct RunSection {
  double t_end = 0, dt_max = 0, max_energy_drift = 0, max_angmom_drift = 0;
  std::vector<double> outputs;
  std::int64_t max_steps = 0;
  bool ignore_drift = false;
};
struct DiagnosticsSection {
  double r_max = 0, clump_sigma = 0, every = 0;
  std::int64_t bins = 0, fourier_bins = 0;
};

struct Scene {
  std::string name;
  DiskSection disk;
  RingsSection rings;
  WaveSection wave;
  ParticlesSection particles;
  SphSection sph;
  GravitySection gravity;
  RunSection run;
  DiagnosticsSection diagnostics;

  // The merged TOML (default + file + overrides) that produced this scene: snapshots keep it so a
  // restart runs the same scene.
  std::string text;

  // Radius of the region where particles are kept: the grid solver's own kept radius (infinite
  // without self-gravity), for the disk-fits check.
  double kept_radius() const;
};

// The compiled-in default scene text (scenes/default.toml).
const std::string& default_scene_text();

// Default, then the file (empty path: none), then each "key=value" of `sets` in order. Keys are dotted
// paths ("particles.count") or a leaf name that is unique across sections ("t_end"); "particles" is
// short for particles.count. Values are TOML ("[5, 10]", "1e-3", "true"); a bare word is a string.
Scene load_scene(const std::string& path, const std::vector<std::string>& sets);
// Refuses (InputError naming the key) a --set that a restart cannot apply: only run.* (times, outputs,
// step cap, drift bounds) and diagnostics.* keys; the rest is the snapshot's state.
void check_restart_sets(const std::vector<std::string>& sets);
// The same from scene text already merged (a snapshot's), with further overrides.
Scene scene_from_text(const std::string& text, const std::vector<std::string>& sets);

}  // namespace diskgrav::sph
