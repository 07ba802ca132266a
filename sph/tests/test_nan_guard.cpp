// NaN guards: a drift that is NaN stops the run and is named (the checks are written !(x <= bound)),
// a restart refuses a snapshot holding a non-finite particle value, time or tally, naming it, and a
// restart's --set may change only run.* and diagnostics.* keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/scene.hpp"
#include "diskgrav/sph/simulation.hpp"
#include "diskgrav/sph/snapshot.hpp"

using namespace diskgrav;
using namespace diskgrav::sph;

namespace {

const double not_a_number = std::numeric_limits<double>::quiet_NaN();

std::filesystem::path temp_folder(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("diskgrav_nan_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

Scene small_scene() {
  return load_scene(std::string(DISKGRAV_SCENES) + "/hot-disk.toml",
                    {"particles=400", "t_end=0.02", "run.outputs=[0.01]"});
}

// The snapshot of a small disk at t = 0, with `spoil` applied.
template <class F>
Snapshot spoiled_snapshot(F&& spoil) {
  Simulation sim(small_scene());
  sim.initialise();
  Snapshot s = sim.snapshot();
  spoil(s);
  return s;
}

// The InputError message of reading `s` back after writing it, or "" if the read succeeds.
std::string read_error(const Snapshot& s, const std::string& name) {
  const auto path = temp_folder(name) / "snapshot_0000.h5";
  write_snapshot(path, s, 1);
  try {
    (void)read_snapshot(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(NanGuard, EnergyDriftThatIsNaNStopsTheRunNamingTheEnergy) {
  const Snapshot s = spoiled_snapshot([](Snapshot& s) { s.state.energy0 = not_a_number; });
  Simulation sim(small_scene());
  sim.restore(s);
  EXPECT_EQ(sim.run(temp_folder("energy"), false), RunStatus::drift);
  EXPECT_NE(sim.message().find("total energy drifted by nan"), std::string::npos) << sim.message();
}

TEST(NanGuard, AngularMomentumDriftThatIsNaNStopsTheRun) {
  const Snapshot s = spoiled_snapshot([](Snapshot& s) { s.state.lz0 = not_a_number; });
  Simulation sim(small_scene());
  sim.restore(s);
  EXPECT_EQ(sim.run(temp_folder("lz"), false), RunStatus::drift);
  EXPECT_NE(sim.message().find("angular momentum drifted by nan"), std::string::npos) << sim.message();
}

TEST(NanGuard, RestartRefusesANonFiniteParticleValueNamingFieldAndIndex) {
  const std::string e = read_error(spoiled_snapshot([](Snapshot& s) { s.particles.x[7] = not_a_number; }), "x");
  EXPECT_NE(e.find("dataset 'x' holds nan at index 7"), std::string::npos) << e;
  const std::string v = read_error(spoiled_snapshot([](Snapshot& s) { s.particles.vy[0] = INFINITY; }), "vy");
  EXPECT_NE(v.find("dataset 'vy' holds inf at index 0"), std::string::npos) << v;
}

TEST(NanGuard, RestartRefusesANonFiniteTimeOrTally) {
  const std::string t = read_error(spoiled_snapshot([](Snapshot& s) { s.state.time = not_a_number; }), "time");
  EXPECT_NE(t.find("attribute 'time' is nan"), std::string::npos) << t;
  const std::string a = read_error(spoiled_snapshot([](Snapshot& s) { s.state.lost.energy = -INFINITY; }), "tally");
  EXPECT_NE(a.find("attribute 'lost_energy' is -inf"), std::string::npos) << a;
  EXPECT_EQ(read_error(spoiled_snapshot([](Snapshot&) {}), "good"), "");
}

TEST(NanGuard, RestartSetsOnlyRunAndDiagnosticsKeys) {
  EXPECT_NO_THROW(check_restart_sets({"t_end=2", "run.outputs=[1]", "max_steps=5", "diagnostics.every=0.5"}));
  for (const char* set : {"particles=50", "disk.mass=0.1", "gravity.cell=0.01", "sph.eta=3", "name=x"}) {
    try {
      check_restart_sets({set});
      ADD_FAILURE() << set << " accepted on a restart";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("only run.* and diagnostics.*"), std::string::npos) << e.what();
    }
  }
}

TEST(NanGuard, ParticleAtANonFinitePositionFailsTheRunInsteadOfCountingAsLost) {
  GravityCoupling coupling(nullptr, 1.0, 0.05);
  Particles p;
  p.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.x[i] = 0.5;
    p.m[i] = 1;
    p.id[i] = static_cast<std::int64_t>(10 + i);
  }
  p.y[1] = not_a_number;
  Tally accreted, lost;
  try {
    coupling.remove(p, accreted, lost, [](std::size_t) { return 0.0; });
    ADD_FAILURE() << "a NaN particle was removed as lost";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1 (id 11)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lost.count, 0);
  EXPECT_EQ(p.size(), 3u);
}
