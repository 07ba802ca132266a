// The run loop: KDK steps with output times hit exactly, outputs, drift checks, Ctrl-C, restart.
#include "diskgrav/sph/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <numbers>
#include <optional>

#include "diskgrav/atomic_output.hpp"
#include "diskgrav/solver_factory.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/provenance.hpp"
#include "diskgrav/sph/boundary_rings.hpp"
#include "diskgrav/sph/time_series.hpp"

namespace diskgrav::sph {

namespace {

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted = true; }

// Diagnostics-only records each time t passes a multiple of diagnostics.every (the state is not
// touched, so restarts stay exact).
struct RecordTimes {
  double every, next;
  RecordTimes(double every, double t) : every(every), next(every > 0 ? (std::floor(t / every + 1e-9) + 1) * every : INFINITY) {}
  // One test for "t has reached a record time", used both to write the record and to move past it:
  // t summed from equal steps lands a rounding error short of a multiple of `every` (t = 2.4999...
  // from dt = 0.002), and a stricter test for the write skipped every record from then on.
  static bool reached(double t, double when) { return t >= when - 1e-12 * when; }
  bool due(double t) const { return reached(t, next); }
  void pass(double t) {
    while (reached(t, next)) next += every;
  }
};

// The progress line on stderr, every two seconds at most: t, step, dt, particles and the ETA.
class ProgressLine {
 public:
  ProgressLine(bool on, double t_start) : on_(on), tty_(isatty(2)), t_start_(t_start) {}
  bool due() {
    now_ = std::chrono::steady_clock::now();
    if (!on_ || now_ - last_ <= std::chrono::seconds(2)) return false;
    last_ = now_;
    return true;
  }
  void print(double t, double t_end, std::int64_t step, double dt, std::size_t particles) const {
    const double wall = std::chrono::duration<double>(now_ - start_).count();
    const double eta = t > t_start_ ? wall * (t_end - t) / (t - t_start_) : 0;
    fmt::print(stderr, "{}sph: t = {:.4f} / {}  step {}  dt = {:.3e}  particles {}  ETA {:.0f} s{}", tty_ ? "\r" : "", t,
               t_end, step, dt, particles, eta, tty_ ? "   " : "\n");
  }
  void finish() const {
    if (on_ && tty_) fmt::print(stderr, "\n");
  }

 private:
  bool on_, tty_;
  double t_start_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_, now_ = start_;
};

StepCriteria step_criteria(const Scene& s) {
  StepCriteria c;
  c.courant = s.sph.courant;
  c.force = s.sph.force_factor;
  c.dt_max = s.run.dt_max;
  c.validate();
  return c;
}

}  // namespace

GravityCoupling make_gravity(const Scene& s) {
  return GravityCoupling(s.gravity.solver ? make_solver(*s.gravity.solver) : nullptr, s.disk.central_mass,
                         s.sph.accretion_radius);
}

int exit_code(RunStatus s) {
  switch (s) {
    case RunStatus::finished:
    case RunStatus::step_cap: return 0;
    case RunStatus::interrupted: return 130;
    case RunStatus::drift: return 4;
  }
  return 1;
}

Simulation::Simulation(const Scene& scene)
    : scene_(scene),
      disk_(DiskModel::from(scene)),
      hydro_(scene.sph.hydro),
      gravity_(make_gravity(scene)),
      criteria_(step_criteria(scene)),
      diagnostics_(scene, disk_) {
  for (double t : scene.run.outputs)
    if (t < scene.run.t_end) times_.push_back(t);
  std::sort(times_.begin(), times_.end());
  times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  times_.push_back(scene.run.t_end);
}

void Simulation::compute_forces(double dt) {
  auto t = PhaseClock::now();
  hydro_.density(particles_);
  timers_.add("density", lap_seconds(t));
  hydro_.viscosity_switch(particles_, dt);
  if (hydro_.params().cullen_dehnen) timers_.add("viscosity-switch", lap_seconds(t));
  hydro_.forces(particles_);
  timers_.add("hydro-forces", lap_seconds(t));
  const SolveReport* r = gravity_.add_accelerations(particles_, &timers_, &solver_timers_);
  last_iterations_ = r ? r->iterations : 0;
  last_residual_ = r ? r->residual : 0.0;
  state_.gravity_iterations += last_iterations_;
  const BoundaryLoad load = take_constraint_forces(particles_, scene_.sph.boundary_spin == BoundarySpin::fixed);
  state_.boundary_torque = load.torque;
  state_.boundary_power = load.power;
}

void Simulation::remove_particles() {
  auto t = PhaseClock::now();
  gravity_.remove(particles_, state_.accreted, state_.lost,
                  [&](std::size_t i) { return hydro_.specific_energy(particles_, i); });
  timers_.add("removal", lap_seconds(t));
  if (particles_.size() == 0) throw SolveError("every particle has left the simulation");
}

void Simulation::start_state(const PlacementReport& placed) {
  // The run starts at step 0 with what the placement measured: the rim clamped, the boundary load of
  // the final force pass, the mass not placed, and the conserved totals to measure drift against.
  const double clamped = state_.rim_clamped_mass;
  const std::int64_t clamped_count = state_.rim_clamped_count;
  const BoundaryLoad load{state_.boundary_torque, state_.boundary_power};
  state_ = RunState{};
  state_.boundary_torque = load.torque;
  state_.boundary_power = load.power;
  state_.rim_clamped_mass = clamped;
  state_.rim_clamped_count = clamped_count;
  state_.mass_not_placed = placed.mass_not_placed;
  const Budget b = particle_budget(particles_, hydro_);
  state_.energy0 = b.energy();
  state_.lz0 = b.lz;
}

nlohmann::json Simulation::initial_block(const PlacementReport& placed, bool balanced, std::int64_t held,
                                         std::int64_t held_outer) const {
  const Particles& p = particles_;
  const double clamped = state_.rim_clamped_mass;
  nlohmann::json initial = {{"rings", placed.rings},
                            {"rings_balanced", balanced},
                            {"particles", p.size()},
                            {"particle_mass", p.m.empty() ? 0.0 : p.m[0]},
                            {"mass_on_particles", placed.mass_placed},
                            {"mass_inside_accretion_radius_not_placed", placed.mass_not_placed},
                            {"rim_clamped_mass", clamped},
                            {"rim_clamped_count", state_.rim_clamped_count},
                            {"rim_clamped_fraction", clamped / placed.mass_placed},
                            {"inner_boundary_held", held},
                            {"outer_boundary_held", held_outer}};
  if (glass_.steps > 0)
    initial["glass"] = {{"steps", glass_.steps}, {"moving_fraction", glass_.moving_fraction},
                        {"sigma_rms_lattice", glass_.rms_lattice}, {"sigma_rms_jittered", glass_.rms_jittered},
                        {"sigma_rms_glass", glass_.rms_glass}};
  return initial;
}

void Simulation::initialise() {
  const auto start = PhaseClock::now();
  // A warm-started solve is only as good as its start: the initial state is solved exactly (the
  // direct method on the same discrete equations), then the run continues in the scene's mode (SOR
  // with a budget or a tolerance) warm-started from that solution.
  auto* cylinder = dynamic_cast<CylindricalSolver*>(gravity_.solver());
  const SolveControl run_control = cylinder ? cylinder->control() : SolveControl{};
  if (cylinder) {
    SolveControl converge = run_control;
    converge.method = SolveMethod::direct;
    cylinder->set_control(converge);
  }
  // rings.balanced = false: the rings start with the rotation of the disk without them (measured on
  // that disk's own particles), not in balance with their own pressure and gravity, which would make
  // them a steady state of the linear equations (see impose_wave).
  std::optional<RotationCurve> smooth;
  if (!scene_.rings.balanced && disk_.amplitude > 0) {
    DiskModel without = disk_;
    without.amplitude = 0;
    place_in_equilibrium(without);
    smooth.emplace(particles_);
  }
  const PlacementReport placed = place_in_equilibrium(disk_);
  Particles& p = particles_;
  if (smooth) smooth->apply(p);
  const Wave wave = Wave::from(scene_);
  if (wave.amplitude > 0) impose_wave(p, wave);
  // The boundary rings hold their particles at their radii from here on (the final force pass is theirs).
  const std::int64_t held =
      scene_.sph.inner_boundary > 0 ? hold_inside(p, scene_.sph.accretion_radius + scene_.sph.inner_boundary) : 0;
  const std::int64_t held_outer =
      scene_.sph.outer_boundary > 0 ? hold_outside(p, scene_.disk.radius - scene_.sph.outer_boundary) : 0;
  compute_forces();
  if (cylinder) cylinder->set_control(run_control);
  start_state(placed);
  initial_ = initial_block(placed, !smooth, held, held_outer);
  placement_seconds_ = std::chrono::duration<double>(PhaseClock::now() - start).count();
}

PlacementReport Simulation::place_in_equilibrium(const DiskModel& disk) {
  PlacementReport placed;
  particles_ = place_disk(disk, static_cast<std::size_t>(scene_.particles.count), scene_.sph.accretion_radius, scene_.sph.hydro.eta,
                          static_cast<unsigned long long>(scene_.particles.seed), placed);
  Particles& p = particles_;
  if (scene_.particles.glass_steps > 0)  // its own random stream, so the ring phases stay those of the seed
    glass_ = relax_to_glass(p, disk, scene_.sph.accretion_radius, hydro_.params(), scene_.particles.glass_steps,
                            static_cast<unsigned long long>(scene_.particles.seed) ^ 0x9e3779b97f4a7c15ULL);
  remove_particles();  // a ring at the very edge of a grid's kept region
  // Entropy from T(r) of the unperturbed profile and the particle's own SPH sigma: p* = T sigma.
  hydro_.density(p);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.entropy[i] = disk.temperature_at(std::hypot(p.x[i], p.y[i])) * std::pow(p.sigma[i], 1 - scene_.disk.gamma);
  // Rotational equilibrium v_phi^2 / r = -g_r with the code's own pressure force and gravity at the
  // particles (docs/method.md §2), v = 0 while measuring so no viscosity acts.
  std::fill(p.vx.begin(), p.vx.end(), 0.0);
  std::fill(p.vy.begin(), p.vy.end(), 0.0);
  compute_forces();
  state_.gravity_iterations = 0;
  state_.rim_clamped_mass = 0;
  state_.rim_clamped_count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    const double ar = (p.ax[i] * p.x[i] + p.ay[i] * p.y[i]) / r;
    double v2 = -r * ar;
    if (v2 < 0) {  // pressure wins in the thin rim layer: clamp v_phi^2 at zero
      v2 = 0;
      state_.rim_clamped_mass += p.m[i];
      ++state_.rim_clamped_count;
    }
    set_circular_velocity(p, i, std::sqrt(v2));
  }
  return placed;
}

void Simulation::restore(const Snapshot& s) {
  if (s.solver != scene_.gravity.solver_name())
    throw InputError(fmt::format("snapshot solver '{}' differs from the scene's '{}'", s.solver, scene_.gravity.solver_name()));
  particles_ = s.particles;
  state_ = s.state;
  if (auto* c = dynamic_cast<CylindricalSolver*>(gravity_.solver())) c->set_warm_state(s.warm_state);
  initial_ = {{"restarted_from_time", s.state.time}, {"rim_clamped_mass", s.state.rim_clamped_mass},
              {"rim_clamped_count", s.state.rim_clamped_count},
              {"mass_inside_accretion_radius_not_placed", s.state.mass_not_placed}};
}

Snapshot Simulation::snapshot() const {
  Snapshot s;
  s.particles = particles_;
  s.state = state_;
  s.scene_text = scene_.text;
  s.scene_name = scene_.name;
  s.solver = gravity_.solver() ? std::string(gravity_.solver()->name()) : "none";
  s.solver_options = gravity_.solver() ? gravity_.solver()->options() : "";
  if (auto* c = dynamic_cast<const CylindricalSolver*>(gravity_.solver())) {
    s.warm_state.resize(c->warm_state_size());
    c->copy_warm_state(s.warm_state);
  }
  return s;
}

double Simulation::step(double limit) {
  auto t = PhaseClock::now();
  const double nested = timers_.total();
  const double dt = std::min(next_time_step(particles_, criteria_), limit);
  // The boundary's tally in the kicks' own pattern: each force pass's load stands for the half kicks on
  // either side of it, as it would have acted on the held particles.
  auto tally_boundary = [&] {
    state_.boundary_lz += 0.5 * dt * state_.boundary_torque;
    state_.boundary_energy += 0.5 * dt * state_.boundary_power;
  };
  tally_boundary();
  leapfrog_.step(particles_, dt, [&] { remove_particles(); return_held_to_circles(particles_); },
                 [&] { compute_forces(dt); });
  tally_boundary();
  state_.time += dt;
  ++state_.step;
  // The time step, kicks and drift: the step's time less the phases timed inside it.
  const double s = lap_seconds(t);
  timers_.add("integrate", s - (timers_.total() - nested));
  timers_.count_step(particles_.size());
  return dt;
}

double Simulation::drift_energy() const {
  const Budget b = particle_budget(particles_, hydro_);
  const double e = b.energy() + state_.accreted.energy + state_.lost.energy + state_.boundary_energy;
  return std::abs(e - state_.energy0) / std::abs(state_.energy0);
}

double Simulation::drift_lz() const {
  const Budget b = particle_budget(particles_, hydro_);
  const double l = b.lz + state_.accreted.lz + state_.lost.lz + state_.boundary_lz;
  return state_.lz0 != 0 ? std::abs(l - state_.lz0) / std::abs(state_.lz0) : 0.0;
}

void Simulation::write_output(const std::filesystem::path& out, const std::string& file) {
  auto t = PhaseClock::now();
  if (!file.empty()) write_snapshot(out / file, snapshot(), omp_get_max_threads());
  nlohmann::json rec = diagnostics_.record(particles_, hydro_, gravity_, state_.accreted, state_.lost, state_.time);
  rec["step"] = state_.step;
  rec["snapshot"] = file.empty() ? nlohmann::json(nullptr) : nlohmann::json(file);
  // In budget mode the sweeps are fixed and the residual left after them is what grows with the
  // number of dense regions (the paper's cost argument); in tolerance mode the sweeps grow.
  rec["gravity"] = {{"iterations_last_step", last_iterations_}, {"residual_last_step", last_residual_},
                    {"iterations_total", state_.gravity_iterations},
                    {"iterations_per_step", state_.step ? double(state_.gravity_iterations) / state_.step : 0.0}};
  rec["drift"] = {{"energy", drift_energy()}, {"angular_momentum", drift_lz()}};
  rec["boundary"] = {{"lz", state_.boundary_lz}, {"energy", state_.boundary_energy}};  // fixed spin's take
  nlohmann::json& records = series_["records"];
  rec["ring_growth_rate"] = ring_growth_rates(records, rec, disk_.centres.size(), state_.time);
  records.push_back(std::move(rec));
  timers_.add("output", lap_seconds(t));  // the dump and write below fall under other_seconds
  series_["timing"].back() = timing_piece();
  write_text_atomically(out / "diagnostics.json", series_.dump(1) + "\n");
}

nlohmann::json Simulation::timing_piece() const {
  const double wall = std::chrono::duration<double>(PhaseClock::now() - piece_start_).count();
  const double stepping = wall - timers_.seconds("output");
  return {{"first_step", piece_first_step_},
          {"last_step", state_.step},
          {"from_time", piece_from_time_},
          {"to_time", state_.time},
          {"threads", omp_get_max_threads()},
          {"placement_seconds", placement_seconds_},
          {"solver_setup_seconds", gravity_.solver() ? gravity_.solver()->setup_seconds() : 0.0},
          {"wall_seconds", wall},
          {"phases", timers_.phases_json()},
          {"other_seconds", wall - timers_.total()},
          {"solver_phases", solver_timers_.phases_json()},
          {"particle_updates", timers_.particle_updates()},
          {"particle_updates_per_second", stepping > 0 ? timers_.particle_updates() / stepping : 0.0}};
}

void Simulation::start_series(const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  // The series: kept from an earlier run of this output folder up to the restart time.
  EarlierSeries kept;
  if (state_.step > 0) kept = read_earlier_series(out / "diagnostics.json", state_.step, initial_);
  // This call's piece: its timers start now (initialise() used the same phases: not counted here).
  timers_ = PhaseTimers{};
  solver_timers_ = PhaseTimers{};
  piece_start_ = PhaseClock::now();
  piece_first_step_ = state_.step;
  piece_from_time_ = state_.time;
  kept.timing.push_back(nullptr);
  series_ = {{"scene", scene_.name},
             {"scene_toml", scene_.text},
             {"solver", gravity_.solver() ? std::string(gravity_.solver()->name()) : "none"},
             {"solver_options", gravity_.solver() ? gravity_.solver()->options() : ""},
             {"provenance", to_json(collect_provenance(omp_get_max_threads()))},
             {"axes", diagnostics_.axes()},
             {"initial", initial_},
             {"records", kept.records},
             {"timing", kept.timing}};
  if (state_.step == 0) write_output(out, "snapshot_0000.h5");
}

std::optional<RunStatus> Simulation::stop_before_step(const std::filesystem::path& out) {
  if (interrupted) {
    message_ = fmt::format("interrupted at t = {:.6g} (step {}); every snapshot written is complete", state_.time,
                           state_.step);
    return RunStatus::interrupted;
  }
  if (scene_.run.max_steps > 0 && state_.step >= scene_.run.max_steps) {
    write_output(out, "snapshot_stop.h5");
    message_ = fmt::format("stopped at run.max_steps = {} (t = {:.6g}); snapshot_stop.h5 written", scene_.run.max_steps,
                           state_.time);
    return RunStatus::step_cap;
  }
  return std::nullopt;
}

bool Simulation::step_towards(double target) {
  // Land on the output time exactly: the step that would reach or pass it is cut to it.
  const double dt_free = next_time_step(particles_, criteria_);
  const bool land = state_.time + dt_free >= target - 1e-12 * target;
  step(land ? target - state_.time : dt_free);
  if (land) state_.time = target;
  return land;
}

bool Simulation::drifted(const std::filesystem::path& out, bool landed) {
  const double de = drift_energy(), dl = drift_lz();
  const RunSection& r = scene_.run;
  // Written so that a NaN drift trips the check (and is named), never passes it.
  const bool energy = !(de <= r.max_energy_drift), angmom = !(dl <= r.max_angmom_drift);
  if (!energy && !angmom) return false;
  if (!landed) write_output(out, "snapshot_stop.h5");
  message_ = energy
                 ? fmt::format("total energy drifted by {:.3g} > run.max_energy_drift = {} at t = {:.6g} "
                               "(set run.ignore_drift=true to go on)", de, r.max_energy_drift, state_.time)
                 : fmt::format("angular momentum drifted by {:.3g} > run.max_angmom_drift = {} at t = {:.6g} "
                               "(set run.ignore_drift=true to go on)", dl, r.max_angmom_drift, state_.time);
  return true;
}

RunStatus Simulation::run(const std::filesystem::path& out, bool progress) {
  start_series(out);
  interrupted = false;
  auto* previous = std::signal(SIGINT, on_interrupt);
  ProgressLine line(progress, state_.time);
  RecordTimes records(scene_.diagnostics.every, state_.time);
  // The next output time is the first one after t, found from the times themselves rather than
  // from the number of snapshots written: a restart may be given other outputs (--set run.outputs)
  // and must neither step back to an earlier time nor overwrite an earlier snapshot's number.
  std::size_t next = static_cast<std::size_t>(
      std::upper_bound(times_.begin(), times_.end(), state_.time * (1 + 1e-12)) - times_.begin());
  RunStatus status = RunStatus::finished;
  message_.clear();
  while (next < times_.size()) {
    if (const std::optional<RunStatus> stop = stop_before_step(out)) {
      status = *stop;
      break;
    }
    const bool land = step_towards(times_[next]);
    if (land) {
      ++next;
      ++state_.output;
      write_output(out, fmt::format("snapshot_{:04d}.h5", state_.output));
    } else if (records.due(state_.time)) {
      write_output(out, "");
    }
    records.pass(state_.time);
    if ((land || state_.step % 50 == 0) && !scene_.run.ignore_drift && drifted(out, land)) {
      status = RunStatus::drift;
      break;
    }
    if (line.due())
      line.print(state_.time, scene_.run.t_end, state_.step,
                 particles_.size() ? next_time_step(particles_, criteria_) : 0.0, particles_.size());
  }
  std::signal(SIGINT, previous);
  line.finish();
  if (status == RunStatus::finished)
    message_ = fmt::format("t = {} reached in {} steps ({:.3g} particle updates per second); outputs in {}", state_.time,
                           state_.step, timing_piece()["particle_updates_per_second"].get<double>(), out.string());
  return status;
}

}  // namespace diskgrav::sph
