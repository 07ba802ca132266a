// Cartesian backend: the solve per kernel beside the bare FFTW r2c + c2r pair on the same padded grid,
// in one run (single precision beside the single-precision pair, BM_FftwPairSingle), so their ratio is free of machine speed; the setup (plans from wisdom, kernel spectrum),
// the deposit and the interpolation on their own. Benchmarks are templated on the concrete solver
// type: no virtual call in the timed loop. Sizes n = 128 .. 2048 by default, up to 16384 with
// --max-n=N (each size best in its own process: --benchmark_filter='/16384$').
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench_support.hpp"
#include "bench_workload.hpp"
#include "diskgrav/solver_factory.hpp"

namespace {

using namespace diskgrav;
using namespace diskgrav::bench;

// The workload disk on the solver's cells in the solver's own sampling, computed once: loading it is
// then a copy, not an evaluation, so the untimed part of each iteration stays small.
template <class Solver>
std::vector<double> sampled_density(const Solver& solver) {
  const CartesianGrid& g = solver.grid();
  std::vector<double> sigma(g.cells());
#pragma omp parallel for schedule(dynamic, 16)
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      sigma[static_cast<std::size_t>(j) * g.nx + i] = cartesian_cell_sample(workload_disk(), g, solver.sampling(), i, j);
  return sigma;
}

template <class Solver>
Solver make_cartesian(int n, KernelKind kind) {
  CartesianOptions o;
  o.kernel = {kind, kind == KernelKind::softened ? 0.02 : 0.0};
  o.accel = AccelMethod::finite_difference;  // the potential alone is the timed solve
  o.planner = planner();
  o.precision = Solver::precision;
  return make_concrete_solver<Solver>(SolverConfig::of_grid(CartesianGrid::square(n, workload_disk().extent()), o));
}

// The potential solve; the solver's own phase timers are reported as mean seconds per solve.
template <class Solver, KernelKind Kind>
void BM_CartesianSolve(benchmark::State& state) {
  const PeakMemory memory;
  const int n = static_cast<int>(state.range(0));
  Solver solver = make_cartesian<Solver>(n, Kind);
  const std::vector<double> sigma = sampled_density(solver);
  PhaseCounters phases;
  for (auto _ : state) {
    state.PauseTiming();
    solver.load_grid(sigma);  // the in-place forward transform consumes the charges
    state.ResumeTiming();
    phases.add(solver.solve());
  }
  phases.set(state);
  // Construction (planning with this run's planner and wisdom, then the kernel spectrum), once.
  state.counters["plans_seconds"] = solver.setup_report().phase_seconds("plans");
  state.counters["kernel_spectrum_seconds"] = solver.setup_report().phase_seconds("kernel-spectrum");
  set_counters(state, double(n) * n, memory, Fftw::resolve_threads(0), solver.options());
}

// Construction with the plans already in wisdom: planning plus the kernel spectrum (phase counters).
template <class Solver, KernelKind Kind>
void BM_CartesianSetup(benchmark::State& state) {
  const PeakMemory memory;
  const int n = static_cast<int>(state.range(0));
  make_cartesian<Solver>(n, Kind);  // puts the plans into wisdom
  std::string options;
  double plan = 0, spectrum = 0;
  for (auto _ : state) {
    Solver solver = make_cartesian<Solver>(n, Kind);
    plan += solver.setup_report().phase_seconds("plans");
    spectrum += solver.setup_report().phase_seconds("kernel-spectrum");
    options = solver.options();
  }
  state.counters["plans_seconds"] = benchmark::Counter(plan, benchmark::Counter::kAvgIterations);
  state.counters["kernel_spectrum_seconds"] = benchmark::Counter(spectrum, benchmark::Counter::kAvgIterations);
  set_counters(state, double(n) * n, memory, Fftw::resolve_threads(0), options);
}

void register_benchmarks() {
  const int top = max_n(2048);
  auto sizes = [&](benchmark::internal::Benchmark* b) {
    for (int n = 128; n <= top; n *= 2) b->Arg(n);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  using S = CartesianSolver;
  using F = CartesianSolverSingle;
  sizes(benchmark::RegisterBenchmark("BM_FftwPair", BM_FftwPair<double>));
  sizes(benchmark::RegisterBenchmark("BM_FftwPairSingle", BM_FftwPair<float>));
  sizes(benchmark::RegisterBenchmark("BM_CartesianSolve/paper", BM_CartesianSolve<S, KernelKind::paper>));
  sizes(benchmark::RegisterBenchmark("BM_CartesianSolve/lattice", BM_CartesianSolve<S, KernelKind::lattice>));
  sizes(benchmark::RegisterBenchmark("BM_CartesianSolve/integrated", BM_CartesianSolve<S, KernelKind::integrated>));
  sizes(benchmark::RegisterBenchmark("BM_CartesianSolve/lattice-single", BM_CartesianSolve<F, KernelKind::lattice>));
  sizes(benchmark::RegisterBenchmark("BM_CartesianSetup/lattice", BM_CartesianSetup<S, KernelKind::lattice>));
  sizes(benchmark::RegisterBenchmark("BM_Deposit/cartesian", BM_Deposit<S>));
  sizes(benchmark::RegisterBenchmark("BM_Interpolate/cartesian", BM_Interpolate<S>));
}

}  // namespace

template <>
diskgrav::CartesianSolver diskgrav::bench::make_solver<diskgrav::CartesianSolver>(int n) {
  return make_cartesian<CartesianSolver>(n, KernelKind::lattice);
}

int main(int argc, char** argv) { return diskgrav::bench::run(argc, argv, register_benchmarks); }
