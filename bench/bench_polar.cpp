// Polar convolution backend (docs/polar-solver.md): the potential on the paper's uniform grid
// (nr = 200, nphi = 256, radius the workload disk's: the grid covers only the mass) and on a log-polar
// grid of 256 x 512 cells (r0 = R / 100 to R), each on one thread and on all cores, beside the bare
// FFTW transforms of the same size and layout (the angular r2c + c2r batch of nr rings; the 2D r2c +
// c2r pair of the zero-padded nphi x 2 nr array), so each time can be read as a ratio. The kernels'
// construction is reported as the setup_seconds counter.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bench_workload.hpp"
#include "diskgrav/polar_solver.hpp"

namespace {

using namespace diskgrav;
using namespace diskgrav::bench;

PolarGrid bench_grid(RadialSpacing spacing, int nr, int nphi) {
  const double r = workload_radius();
  if (spacing == RadialSpacing::logarithmic) return PolarGrid::logarithmic(nr, nphi, 0.01 * r, r);
  return PolarGrid::uniform({nr, nphi, r / nr});
}

// Args: nr, nphi, threads (0: all cores).
template <RadialSpacing Spacing>
void BM_PolarSolve(benchmark::State& state) {
  const PeakMemory memory;
  PolarOptions o;
  o.planner = planner();
  o.threads = static_cast<int>(state.range(2));
  PolarSolver solver(bench_grid(Spacing, static_cast<int>(state.range(0)), static_cast<int>(state.range(1))), o);
  solver.load_profile(workload_disk());
  PhaseCounters phases;
  for (auto _ : state) phases.add(solver.solve());
  phases.set(state);
  state.counters["setup_seconds"] = solver.setup_seconds();
  set_counters(state, static_cast<double>(solver.cell_count()), memory, Fftw::resolve_threads(o.threads),
               solver.options());
}

// The bare transforms of one solve, planned like the solver's. Args: nr, nphi, threads.
template <RadialSpacing Spacing>
void BM_PolarFftwPair(benchmark::State& state) {
  const int nr = static_cast<int>(state.range(0)), nphi = static_cast<int>(state.range(1));
  const int threads = Fftw::resolve_threads(static_cast<int>(state.range(2)));
  const bool log = Spacing == RadialSpacing::logarithmic;
  const std::size_t reals = log ? 2 * static_cast<std::size_t>(nr) * nphi : static_cast<std::size_t>(nr) * nphi;
  const std::size_t complex = log ? 2 * static_cast<std::size_t>(nphi) * (nr + 1) : 2 * static_cast<std::size_t>(nr) * (nphi / 2 + 1);
  FftwBuffer in(reals), out(reals), spectrum(complex);
  FftwPlan forward, backward;
  {
    Fftw::PlannerLock lock(threads);
    const unsigned flags = planner_flags(planner());
    const int n[] = {nphi};
    forward = FftwPlan(log ? fftw_plan_dft_r2c_2d(nphi, 2 * nr, in.data(), spectrum.complex(), flags)
                           : fftw_plan_many_dft_r2c(1, n, nr, in.data(), nullptr, nr, 1, spectrum.complex(), nullptr,
                                                    nr, 1, flags));
    backward = FftwPlan(log ? fftw_plan_dft_c2r_2d(nphi, 2 * nr, spectrum.complex(), out.data(), flags)
                            : fftw_plan_many_dft_c2r(1, n, nr, spectrum.complex(), nullptr, nr, 1, out.data(), nullptr,
                                                     nr, 1, flags));
  }
  Fftw::save_wisdom(planner());
  for (auto _ : state) {
    forward.execute();
    backward.execute();
  }
  state.counters["solver_threads"] = threads;
}

void register_benchmarks() {
  auto args = [](benchmark::internal::Benchmark* b, int nr, int nphi) {
    b->Args({nr, nphi, 1})->Args({nr, nphi, 0})->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  constexpr auto uniform = RadialSpacing::uniform, log = RadialSpacing::logarithmic;
  args(benchmark::RegisterBenchmark("BM_PolarSolve/uniform", BM_PolarSolve<uniform>), 200, 256);
  args(benchmark::RegisterBenchmark("BM_PolarFftwPair/uniform", BM_PolarFftwPair<uniform>), 200, 256);
  args(benchmark::RegisterBenchmark("BM_PolarSolve/log", BM_PolarSolve<log>), 256, 512);
  args(benchmark::RegisterBenchmark("BM_PolarFftwPair/log", BM_PolarFftwPair<log>), 256, 512);
}

}  // namespace

int main(int argc, char** argv) { return diskgrav::bench::run(argc, argv, register_benchmarks); }
