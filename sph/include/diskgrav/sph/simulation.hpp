// One SPH run of a scene: initial conditions (or a snapshot), the KDK loop with the global time step,
// outputs (snapshots + the JSON diagnostics series), drift checks, interruption, restart.
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diskgrav/sph/diagnostics.hpp"
#include "diskgrav/sph/glass.hpp"
#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/integrator.hpp"
#include "diskgrav/sph/initial_conditions.hpp"
#include "diskgrav/sph/phase_timers.hpp"
#include "diskgrav/sph/scene.hpp"
#include "diskgrav/sph/snapshot.hpp"

namespace diskgrav::sph {

// The gravity of a scene: the backend its [gravity] section names (null for "none"), the central
// body and the accretion and removal radii. Throws InputError for bad options.
GravityCoupling make_gravity(const Scene& scene);

enum class RunStatus { finished, step_cap, interrupted, drift };
int exit_code(RunStatus s);  // 0, 0, 130, 4

class Simulation {
 public:
  // Builds the gravity solver (plans, factorisations) after checking the scene; no particles yet.
  explicit Simulation(const Scene& scene);

  // The disk of the scene at t = 0 in rotational equilibrium (initial_conditions.hpp).
  void initialise();
  // Continues from a snapshot's state (its scene must be this scene).
  void restore(const Snapshot& snapshot);

  // Steps to the scene's t_end (or run.max_steps), writing snapshot_NNNN.h5 at every output time and
  // out/diagnostics.json after each. `progress`: a line on stderr every few seconds. The series'
  // "timing" gains one piece for this call: its steps, wall seconds per phase, particle updates per
  // second (the pieces of earlier calls on the same folder, before a restart, are kept).
  RunStatus run(const std::filesystem::path& out, bool progress);
  // The message of the last run: why it stopped, where the outputs are.
  const std::string& message() const { return message_; }

  // One KDK step of the largest admissible dt, capped at `limit`; returns the dt taken.
  double step(double limit);

  const Scene& scene() const { return scene_; }
  const Particles& particles() const { return particles_; }
  const RunState& state() const { return state_; }
  const GravityCoupling& gravity() const { return gravity_; }
  const Hydro& hydro() const { return hydro_; }
  // What initialise() did: rings, mass not placed, rim mass with v_phi^2 clamped to zero.
  const nlohmann::json& initial_report() const { return initial_; }
  Snapshot snapshot() const;
  // The output times after t = 0: run.outputs up to t_end, and t_end.
  const std::vector<double>& output_times() const { return times_; }

 private:
  // Density, the viscosity switch after a step of dt (0: a start), hydro forces and gravity.
  void compute_forces(double dt = 0);
  // Places `disk` on particles_ (relaxed to a glass if the scene asks), sets entropies and the
  // velocities of rotational equilibrium with the code's own forces (v_phi^2 clamped at 0 where
  // pressure wins, tallied in state_).
  PlacementReport place_in_equilibrium(const DiskModel& disk);
  // After placement: the run state at step 0 (placement's measurements kept) and the t = 0 block of
  // the series (rings, particles, clamped rim, held boundary particles, glass).
  void start_state(const PlacementReport& placed);
  nlohmann::json initial_block(const PlacementReport& placed, bool balanced, std::int64_t held,
                               std::int64_t held_outer) const;
  void remove_particles();
  // A snapshot named `file` (none if empty) and a diagnostics record, diagnostics.json rewritten.
  void write_output(const std::filesystem::path& out, const std::string& file);
  // The steps of run(): the series of this call (an earlier one's kept on a restart) and the t = 0
  // output; why not to step again (Ctrl-C, run.max_steps: its snapshot written); one step towards
  // the output time `target`, landing on it exactly (returns whether it did); whether the drift
  // exceeds the scene's bounds (a stop snapshot written unless the step landed on an output).
  void start_series(const std::filesystem::path& out);
  std::optional<RunStatus> stop_before_step(const std::filesystem::path& out);
  bool step_towards(double target);
  bool drifted(const std::filesystem::path& out, bool landed);
  // This run() call's timing piece, as it stands.
  nlohmann::json timing_piece() const;
  double drift_energy() const;
  double drift_lz() const;

  Scene scene_;
  DiskModel disk_;
  Hydro hydro_;
  Leapfrog leapfrog_;
  GravityCoupling gravity_;
  StepCriteria criteria_;
  Diagnostics diagnostics_;
  Particles particles_;
  RunState state_;
  GlassReport glass_;  // of the last placement (steps = 0: the ring lattice)
  nlohmann::json initial_, series_;
  std::vector<double> times_;
  long last_iterations_ = 0;
  double last_residual_ = 0;  // the solver's relative residual after the last step's solve
  std::string message_;
  // Phase timers of this run() call (the steps' phases; the gravity solver's own phases apart), when
  // it started, and the wall seconds initialise() took (0 after a restart).
  PhaseTimers timers_, solver_timers_;
  PhaseClock::time_point piece_start_{};
  std::int64_t piece_first_step_ = 0;
  double piece_from_time_ = 0, placement_seconds_ = 0;
};

}  // namespace diskgrav::sph
