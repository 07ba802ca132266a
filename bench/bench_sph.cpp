// SPH step cost: one KDK step (density, forces, deposit + solve + interpolate, removal) of the paper's
// disk on each grid, reported as particle updates per second; and the hydro part alone (density +
// forces), so the gravity share follows from the ratio in the same run. Particle counts 20 000 and
// 160 000 by default (BM_.*/640000 with --benchmark_filter for the big scene).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "diskgrav/sph/simulation.hpp"

namespace {

using namespace diskgrav::sph;

std::unique_ptr<Simulation> disk(const std::string& solver, long particles) {
  auto sim = std::make_unique<Simulation>(
      load_scene("", {"particles=" + std::to_string(particles), "gravity.solver=" + solver}));
  sim->initialise();
  return sim;
}

void step(benchmark::State& state, const std::string& solver) {
  auto sim = disk(solver, state.range(0));
  for (auto _ : state) sim->step(1.0);
  state.counters["particle_updates_per_second"] =
      benchmark::Counter(double(sim->particles().size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SphStepCartesian(benchmark::State& state) { step(state, "cartesian"); }
void BM_SphStepCylindrical(benchmark::State& state) { step(state, "cylindrical"); }

void BM_SphHydroOnly(benchmark::State& state) {
  auto sim = disk("cartesian", state.range(0));
  Particles p = sim->particles();
  Hydro hydro(sim->hydro().params());
  for (auto _ : state) {
    hydro.density(p);
    hydro.forces(p);
  }
  state.counters["particle_updates_per_second"] =
      benchmark::Counter(double(p.size()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_SphStepCartesian)->Arg(20000)->Arg(160000)->Arg(640000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SphStepCylindrical)->Arg(20000)->Arg(160000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SphHydroOnly)->Arg(20000)->Arg(160000)->Arg(640000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
