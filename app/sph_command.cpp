// `diskgrav sph SCENE.toml [--set key=value ...] [--out DIR] [--replace] [--restart SNAPSHOT]`: a
// thin-disk SPH run with self-gravity on the scene's grid (docs/sph.md). The scene is read, checked and
// the solver built before anything is written; snapshots and diagnostics.json appear in DIR as they
// are reached. DIR must hold no other run (--replace removes it first); a restart continues into its
// own folder. SPH is serial: under mpirun with more than one rank it is refused.
#include <fmt/format.h>
#include <omp.h>

#include <filesystem>
#include <system_error>

#include "commands.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"
#include "diskgrav/sph/simulation.hpp"
#include "run_folder.hpp"
#include "world.hpp"

namespace diskgrav {

namespace {

struct SphArgs {
  std::string scene, out, restart;
  std::vector<std::string> sets;
  bool quiet = false, replace = false;
};

// The default output folder sph-NAME, for a scene name that names one folder in the current one.
std::filesystem::path default_out(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    throw InputError(fmt::format("scene name '{}' is no folder name (it holds '/' or '..'); give --out", name));
  return "sph-" + name;
}

// How a run uses its folder: a restart into the snapshot's own folder continues its run there.
RunFolder::Use folder_use(const SphArgs& a, const std::filesystem::path& out) {
  if (!a.restart.empty()) {
    std::error_code ec;
    const std::filesystem::path own = std::filesystem::path(a.restart).parent_path();
    if (std::filesystem::equivalent(out, own.empty() ? "." : own, ec)) {
      if (a.replace) throw InputError("--replace with --restart into the snapshot's own folder would remove the run it continues");
      return RunFolder::Use::continuing;
    }
  }
  return a.replace ? RunFolder::Use::replace : RunFolder::Use::fresh;
}

// The particles' arrays (Particles::fields() and id), a snapshot's copy of them, and the neighbour
// search's, before the gravity solver is built.
void require_particle_memory(const sph::Scene& scene) {
  const std::size_t per_particle = 2 * (sph::Particles::fields().size() + 1) * sizeof(double) + 8 * sizeof(double);
  require_memory(static_cast<std::size_t>(scene.particles.count) * per_particle,
                 fmt::format("particles.count = {}", scene.particles.count));
}

int run_sph(const SphArgs& a) {
  if (world().distributed())
    throw InputError(fmt::format("sph is serial: run it without mpirun (here {} ranks would write one folder)",
                                 world().size));
  std::unique_ptr<sph::Simulation> sim;
  std::filesystem::path out = a.out;
  std::unique_ptr<RunFolder> folder;
  if (!a.restart.empty()) {
    if (!a.scene.empty()) throw InputError("--restart takes its scene from the snapshot; give no scene file");
    sph::check_restart_sets(a.sets);
    const sph::Snapshot snap = sph::read_snapshot(a.restart);
    if (out.empty()) out = std::filesystem::path(a.restart).parent_path();
    if (out.empty()) out = ".";
    const RunFolder::Use use = folder_use(a, out);
    RunFolder::check(out, use);
    const sph::Scene scene = sph::scene_from_text(snap.scene_text, a.sets);
    require_particle_memory(scene);
    sim = std::make_unique<sph::Simulation>(scene);
    sim->restore(snap);
    folder = std::make_unique<RunFolder>(out, use);
  } else {
    const sph::Scene scene = sph::load_scene(a.scene, a.sets);
    if (out.empty()) out = default_out(scene.name);
    const RunFolder::Use use = folder_use(a, out);
    RunFolder::check(out, use);
    require_particle_memory(scene);
    sim = std::make_unique<sph::Simulation>(scene);
    folder = std::make_unique<RunFolder>(out, use);
    sim->initialise();
    const auto& init = sim->initial_report();
    if (!a.quiet)
      fmt::print(stderr, "sph: {} particles on {} rings; v_phi^2 clamped to 0 for {} particles ({:.3g} of the mass)\n",
                 init["particles"].get<std::size_t>(), init["rings"].get<std::size_t>(),
                 init["rim_clamped_count"].get<std::int64_t>(), init["rim_clamped_fraction"].get<double>());
  }
  const sph::RunStatus status = sim->run(out, !a.quiet);
  fmt::print(stderr, "sph: {}\n", sim->message());
  return sph::exit_code(status);
}

}  // namespace

void add_sph_command(CLI::App& app) {
  auto args = std::make_shared<SphArgs>();
  CLI::App* cmd = app.add_subcommand("sph", "thin-disk SPH with self-gravity on either grid (docs/sph.md)");
  cmd->add_option("scene", args->scene, "scene TOML file (keys of scenes/default.toml); none: the default scene");
  cmd->add_option("--set", args->sets,
                  "override a scene key, e.g. --set particles=20000 --set t_end=1 (on a restart: run.* and "
                  "diagnostics.* keys only)")
      ->allow_extra_args(false);
  cmd->add_option("--out", args->out, "output folder (default sph-NAME, or the snapshot's folder on restart); "
                                      "it must hold no other run");
  cmd->add_flag("--replace", args->replace,
                "remove the earlier run in the output folder first (its snapshot_*.h5 and diagnostics.json only)");
  cmd->add_option("--restart", args->restart, "continue bit for bit from this snapshot (into its own folder by default)");
  cmd->add_flag("--quiet", args->quiet, "no progress line");
  cmd->callback([args] {
    const int rc = run_sph(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace diskgrav
