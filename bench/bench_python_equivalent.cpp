// The C++ side of python/bench_python.py: what one Python `CartesianSolver.solve(sigma, out=phi)` does,
// timed as a whole: load the density (checked, copied into the padded buffer), solve, copy Phi out
// into the caller's array. The lattice kernel on the clumps workload disk, point-sampled as the
// Python script samples it; arguments n (cells per side) and the solver's thread count.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "bench_support.hpp"
#include "bench_workload.hpp"
#include "diskgrav/cartesian_solver.hpp"

namespace {

using namespace diskgrav;
using namespace diskgrav::bench;

void BM_LoadSolveCopy(benchmark::State& state) {
  const PeakMemory memory;
  const int n = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  CartesianOptions o;  // the Python module's defaults: lattice, fd, double
  o.planner = planner();
  o.threads = threads;
  CartesianSolver solver(CartesianGrid::square(n, workload_disk().extent()), o);
  const CartesianGrid& g = solver.grid();
  std::vector<double> sigma(g.cells()), phi(g.cells());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      sigma[static_cast<std::size_t>(j) * g.nx + i] = cartesian_cell_sample(workload_disk(), g, Sampling::point, i, j);
  for (auto _ : state) {
    solver.load_grid(sigma);
    solver.solve();
    std::copy(solver.phi().begin(), solver.phi().end(), phi.begin());
    benchmark::DoNotOptimize(phi.data());
  }
  set_counters(state, double(n) * n, memory, Fftw::resolve_threads(threads), solver.options());
}

void register_benchmarks() {
  const int top = max_n(1024);
  auto* b = benchmark::RegisterBenchmark("BM_LoadSolveCopy", BM_LoadSolveCopy);
  for (int n = 256; n <= top; n *= 2)
    for (int threads : {1, 2, 4, 8, 16}) b->Args({n, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) { return diskgrav::bench::run(argc, argv, register_benchmarks); }
