// `diskgrav sph SCENE.toml [--set key=value ...] [--out DIR] [--restart SNAPSHOT]`: a thin-disk SPH run
// with self-gravity on the scene's grid (docs/sph.md). The scene is read, checked and the solver built
// before anything is written; snapshots and diagnostics.json appear in DIR as they are reached.
#include <fmt/format.h>
#include <omp.h>

#include <filesystem>

#include "commands.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/sph/simulation.hpp"

namespace diskgrav {

namespace {

struct SphArgs {
  std::string scene, out, restart;
  std::vector<std::string> sets;
  bool quiet = false;
};

int run_sph(const SphArgs& a) {
  std::unique_ptr<sph::Simulation> sim;
  std::filesystem::path out = a.out;
  if (!a.restart.empty()) {
    if (!a.scene.empty()) throw InputError("--restart takes its scene from the snapshot; give no scene file");
    const sph::Snapshot snap = sph::read_snapshot(a.restart);
    sim = std::make_unique<sph::Simulation>(sph::scene_from_text(snap.scene_text, a.sets));
    sim->restore(snap);
    if (out.empty()) out = std::filesystem::path(a.restart).parent_path();
    if (out.empty()) out = ".";
  } else {
    const sph::Scene scene = sph::load_scene(a.scene, a.sets);
    sim = std::make_unique<sph::Simulation>(scene);
    if (out.empty()) out = "sph-" + scene.name;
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
  cmd->add_option("--set", args->sets, "override a scene key, e.g. --set particles=20000 --set t_end=1")
      ->allow_extra_args(false);
  cmd->add_option("--out", args->out, "output folder (default sph-NAME, or the snapshot's folder on restart)");
  cmd->add_option("--restart", args->restart, "continue bit for bit from this snapshot");
  cmd->add_flag("--quiet", args->quiet, "no progress line");
  cmd->callback([args] {
    const int rc = run_sph(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace diskgrav
