// Cylindrical backend: the solve cold (from zero, tolerance mode), warm (from the previous solution
// after the density turned by one cell, the paper's time-step situation) and by the direct method;
// one SOR sweep (fixed budget of one) with its phases; deposit and interpolation. Grids nr x 2nr with
// nz = nr (hz = hr, height = radius) and radius twice the workload disk's; nr = 64 .. 256 by default,
// 512 with --max-n=512. The `sor_iterations` counter (SOR sweeps per solve, summed over the harmonics)
// is deterministic for a fixed input and FFTW_ESTIMATE plans; the CI check compares it exactly.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bench_workload.hpp"
#include "diskgrav/solver_factory.hpp"

namespace {

using namespace diskgrav;
using namespace diskgrav::bench;

// The nr x 2nr grid of radius twice the workload disk's, solved as asked.
SolverConfig bench_config(int nr, SolveMethod method, StartMode start, long budget) {
  CylindricalOptions o;
  o.control.method = method;
  o.control.start = start;
  o.control.budget = budget;
  o.planner = planner();
  return SolverConfig::of_grid(CylindricalGrid{nr, 2 * nr, 2.0 * workload_radius() / nr}, o);
}

// The density turned by exactly one cell in phi: a[k][i] = b[k - 1][i], no interpolation error.
std::vector<double> turned_by_one_cell(std::span<const double> sigma, int nr, int nphi) {
  std::vector<double> out(sigma.size());
  for (int k = 0; k < nphi; ++k)
    std::copy_n(sigma.data() + static_cast<std::size_t>((k + nphi - 1) % nphi) * nr, nr,
                out.data() + static_cast<std::size_t>(k) * nr);
  return out;
}

template <SolveMethod Method, StartMode Start, long Budget>
void BM_CylindricalSolve(benchmark::State& state) {
  const PeakMemory memory;
  const int nr = static_cast<int>(state.range(0));
  CylindricalSolver solver = make_concrete_solver<CylindricalSolver>(bench_config(nr, Method, Start, Budget));
  solver.load_profile(workload_disk());
  const std::vector<double> density(solver.density().begin(), solver.density().end());
  const std::vector<double> turned = turned_by_one_cell(density, nr, 2 * nr);
  if (Start == StartMode::warm) solver.solve();  // a converged solution to start from
  PhaseCounters phases;
  bool odd = false;
  for (auto _ : state) {
    state.PauseTiming();
    // Warm: alternate the two densities, so each solve starts one cell's turn away from its answer.
    solver.load_grid(Start == StartMode::warm && (odd = !odd) ? turned : density);
    state.ResumeTiming();
    phases.add(solver.solve());
  }
  phases.set(state);
  // Not "iterations": Google Benchmark's JSON has its own field of that name (the loop count).
  state.counters["sor_iterations"] =
      benchmark::Counter(static_cast<double>(phases.iterations()), benchmark::Counter::kAvgIterations);
  set_counters(state, static_cast<double>(solver.cell_count()) * solver.domain().nz, memory,
               Fftw::resolve_threads(0), solver.options());
}

void register_benchmarks() {
  const int top = std::min(max_n(256), 512);  // the cylindrical sizes stop at nr = 512
  auto sizes = [&](benchmark::internal::Benchmark* b) {
    for (int nr = 64; nr <= top; nr *= 2) b->Arg(nr);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  using S = CylindricalSolver;
  // The machine's yardstick in this executable's own run, so a cylindrical time can be judged as a
  // ratio (scripts/perf-check): the bare pair of a 512^2 padded grid, named apart from
  // bench_cartesian's BM_FftwPair/<n> so that names stay unique across the executables.
  benchmark::RegisterBenchmark("BM_FftwPairYardstick", BM_FftwPair<double>)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
  sizes(benchmark::RegisterBenchmark("BM_CylindricalSolve/sor-cold",
                                     BM_CylindricalSolve<SolveMethod::sor, StartMode::cold, 0>));
  sizes(benchmark::RegisterBenchmark("BM_CylindricalSolve/sor-warm",
                                     BM_CylindricalSolve<SolveMethod::sor, StartMode::warm, 0>));
  sizes(benchmark::RegisterBenchmark("BM_CylindricalSolve/direct",
                                     BM_CylindricalSolve<SolveMethod::direct, StartMode::cold, 0>));
  sizes(benchmark::RegisterBenchmark("BM_CylindricalSweep",
                                     BM_CylindricalSolve<SolveMethod::sor, StartMode::warm, 1>));
  sizes(benchmark::RegisterBenchmark("BM_Deposit/cylindrical", BM_Deposit<S>));
  sizes(benchmark::RegisterBenchmark("BM_Interpolate/cylindrical", BM_Interpolate<S>));
}

}  // namespace

template <>
diskgrav::CylindricalSolver diskgrav::bench::make_solver<diskgrav::CylindricalSolver>(int nr) {
  return make_concrete_solver<CylindricalSolver>(bench_config(nr, SolveMethod::sor, StartMode::warm, 0));
}

int main(int argc, char** argv) { return diskgrav::bench::run(argc, argv, register_benchmarks); }
