// Cartesian solve per kernel beside the bare FFTW r2c + c2r pair on the same padded grid, in one run,
// so their ratio is free of machine speed. Sizes n = 128 .. 2048 by default; larger with
// --benchmark_filter (e.g. 'BM_.*/4096'). Planner: $DISKGRAV_PLANNER (default measure).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include "diskgrav/cartesian_solver.hpp"

namespace {

using namespace diskgrav;

Planner bench_planner() {
  const char* p = std::getenv("DISKGRAV_PLANNER");
  return parse_planner(p && *p ? p : "measure");
}

void BM_FftwPair(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), N = 2 * n;
  const std::size_t nxc = N / 2 + 1;
  FftwBuffer buf(static_cast<std::size_t>(N) * 2 * nxc);
  FftwPlan r2c, c2r;
  {
    Fftw::PlannerLock lock(0);
    const unsigned flags = planner_flags(bench_planner());
    r2c = FftwPlan(fftw_plan_dft_r2c_2d(N, N, buf.data(), buf.complex(), flags));
    c2r = FftwPlan(fftw_plan_dft_c2r_2d(N, N, buf.complex(), buf.data(), flags));
  }
  Fftw::save_wisdom(bench_planner());
  for (auto _ : state) {
    r2c.execute();
    c2r.execute();
    benchmark::ClobberMemory();
  }
  state.counters["cells_per_second"] = benchmark::Counter(double(n) * n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = Fftw::resolve_threads(0);
  state.SetLabel(std::string("planner=") + std::string(planner_name(bench_planner())));
}

template <KernelKind Kind>
void BM_CartesianSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const CartesianGrid grid = CartesianGrid::square(n, 1.0);
  CartesianOptions o;
  o.kernel = {Kind, Kind == KernelKind::softened ? 0.02 : 0.0};
  o.accel = AccelMethod::finite_difference;  // the potential alone is the timed solve
  o.planner = bench_planner();
  CartesianSolver solver(grid, o);
  std::vector<double> sigma(grid.cells());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double r2 = grid.xc(i) * grid.xc(i) + grid.yc(j) * grid.yc(j);
      sigma[static_cast<std::size_t>(j) * n + i] = r2 < 1 ? std::sqrt(1 - r2) : 0.0;
    }
  for (auto _ : state) {
    state.PauseTiming();
    solver.load_grid(sigma);  // the padded charges are consumed by the in-place transform
    state.ResumeTiming();
    benchmark::DoNotOptimize(solver.solve().seconds);
  }
  state.counters["cells_per_second"] = benchmark::Counter(double(n) * n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = Fftw::resolve_threads(0);
  state.SetLabel(solver.options());
}

#define DISKGRAV_SIZES RangeMultiplier(2)->Range(128, 2048)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK(BM_FftwPair)->DISKGRAV_SIZES;
BENCHMARK_TEMPLATE(BM_CartesianSolve, KernelKind::paper)->Name("BM_CartesianSolve/paper")->DISKGRAV_SIZES;
BENCHMARK_TEMPLATE(BM_CartesianSolve, KernelKind::lattice)->Name("BM_CartesianSolve/lattice")->DISKGRAV_SIZES;
BENCHMARK_TEMPLATE(BM_CartesianSolve, KernelKind::integrated)->Name("BM_CartesianSolve/integrated")->DISKGRAV_SIZES;

}  // namespace

BENCHMARK_MAIN();
