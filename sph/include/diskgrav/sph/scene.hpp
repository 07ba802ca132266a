// SPH scenes: TOML files with sections and units (scenes/default.toml, compiled in), every key of which
// a scene file or a `--set key=value` may override. A key that the default lacks, a value of the wrong
// type or out of range is an InputError naming it, raised before any work.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace diskgrav::sph {

struct Scene {
  std::string name;
  // [disk]
  double disk_mass = 0, disk_radius = 0, central_mass = 0, gamma = 0, temperature = 0, temperature_radius = 0,
         temperature_exponent = 1, inner_taper = 0;
  // [rings]
  double ring_amplitude = 0, ring_width = 0;
  std::vector<double> ring_centres;
  bool rings_balanced = true;
  // [wave]
  double wave_amplitude = 0, wave_length = 0, wave_centre = 0, wave_extent = 0, wave_fit_start = 0, wave_fit_end = 0;
  // [particles]
  std::int64_t particles = 0, seed = 0, glass_steps = 0;
  // [sph]
  double eta = 0, alpha = 0, courant = 0, force_factor = 0, accretion_radius = 0, inner_boundary = 0,
         outer_boundary = 0;
  bool balsara = true, cullen_dehnen = false, integral_gradients = false;
  std::string boundary_spin = "free";  // the held rings: "free" to turn, or "fixed" at their initial rotation
  // [gravity]
  std::string solver, planner, kernel, accel, mode;
  std::int64_t threads = 0, nphi = 0, budget = 0, max_iter = 0;
  double cell = 0, half_width = 0, hr = 0, radius = 0, tolerance = 0;
  // [run]
  double t_end = 0, dt_max = 0, max_energy_drift = 0, max_angmom_drift = 0;
  std::vector<double> outputs;
  std::int64_t max_steps = 0;
  bool ignore_drift = false;
  // [diagnostics]
  double r_max = 0, clump_sigma = 0, diagnostics_every = 0;
  std::int64_t bins = 0, fourier_bins = 0;

  // The merged TOML (default + file + overrides) that produced this scene: snapshots keep it so a
  // restart runs the same scene.
  std::string text;

  // Radius of the region where particles are kept (removal radius), for the disk-fits check.
  double kept_radius() const;
};

// The compiled-in default scene text (scenes/default.toml).
const std::string& default_scene_text();

// Default, then the file (empty path: none), then each "key=value" of `sets` in order. Keys are dotted
// paths ("particles.count") or a leaf name that is unique across sections ("t_end"); "particles" is
// short for particles.count. Values are TOML ("[5, 10]", "1e-3", "true"); a bare word is a string.
Scene load_scene(const std::string& path, const std::vector<std::string>& sets);
// The same from scene text already merged (a snapshot's), with further overrides.
Scene scene_from_text(const std::string& text, const std::vector<std::string>& sets);

}  // namespace diskgrav::sph
