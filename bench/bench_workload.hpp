// The workload every benchmark solves (the clumps disk of the accuracy harness: a smooth disk with
// dense clumps, the case where iterative solvers work hardest) and the benchmarks written once for
// every executable: the bare FFTW pair (the machine's yardstick), particle deposit and interpolation
// for any solver type, and the solver's phase timers as counters.
#pragma once
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string_view>
#include <vector>

#include "bench_support.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/gravity_solver.hpp"

namespace diskgrav::bench {

inline const AnalyticDisk& workload_disk() {
  static const auto disk = make_disk("clumps");
  return *disk;
}

// Radius of the disk's mass that both grids cover (the Cartesian square's half width at most).
inline double workload_radius() {
  return std::min(workload_disk().support_radius(), workload_disk().extent());
}

// Each concrete solver type says how the suite builds it at size n (defined in its bench file).
template <class Solver>
Solver make_solver(int n);

// Sum of a solver's phase seconds over the timed solves, reported as mean seconds per solve.
class PhaseCounters {
 public:
  void add(const SolveReport& r) {
    for (std::size_t p = 0; p < r.phases; ++p) {
      std::size_t k = 0;
      while (k < count_ && names_[k] != r.phase[p].name) ++k;
      if (k == count_ && count_ < names_.size()) names_[count_++] = r.phase[p].name;
      if (k < count_) seconds_[k] += r.phase[p].seconds;
    }
    iterations_ += r.iterations;
  }
  void set(benchmark::State& state) const {
    for (std::size_t k = 0; k < count_; ++k)
      state.counters[std::string(names_[k]) + "_seconds"] =
          benchmark::Counter(seconds_[k], benchmark::Counter::kAvgIterations);
  }
  long iterations() const { return iterations_; }

 private:
  std::array<std::string_view, SolveReport::max_phases> names_{};
  std::array<double, SolveReport::max_phases> seconds_{};
  std::size_t count_ = 0;
  long iterations_ = 0;
};

// Equal-mass particles drawn from the workload disk's sigma by rejection (fixed seed), about one
// per four cells of the solver's grid, inside the disk's covered radius.
struct Particles {
  std::vector<double> x, y, m;
  std::vector<Vec2> points;
  ParticleView view() const { return {x, y, m}; }
};
inline Particles workload_particles(std::size_t count) {
  Particles p;
  std::mt19937_64 rng(20261214);
  const double r_max = 0.95 * workload_radius();
  std::uniform_real_distribution<double> u(-r_max, r_max);
  double peak = 0;
  for (int k = 0; k < 4096; ++k) peak = std::max(peak, workload_disk().sigma(u(rng), u(rng)));
  std::uniform_real_distribution<double> accept(0, 1.2 * peak);
  while (p.x.size() < count) {
    const double x = u(rng), y = u(rng);
    if (x * x + y * y > r_max * r_max || accept(rng) > workload_disk().sigma(x, y)) continue;
    p.x.push_back(x);
    p.y.push_back(y);
    p.points.push_back({x, y});
  }
  p.m.assign(count, workload_disk().mass() / static_cast<double>(count));
  return p;
}

// One in-place r2c + c2r pair of the padded 2n x 2n grid with the solver's planner and threads: the
// reference every solve is divided by (docs/design.md "Performance conventions").
template <class Real>
void BM_FftwPair(benchmark::State& state) {
  const PeakMemory memory;
  const int n = static_cast<int>(state.range(0)), N = 2 * n;
  BasicFftwBuffer<Real> buf(static_cast<std::size_t>(N) * 2 * (N / 2 + 1));
  BasicFftwPlan<Real> r2c, c2r;
  {
    Fftw::PlannerLock lock(0);
    const unsigned flags = planner_flags(planner());
    r2c = BasicFftwPlan<Real>(FftwApi<Real>::plan_r2c_2d(N, N, buf.data(), buf.complex(), flags));
    c2r = BasicFftwPlan<Real>(FftwApi<Real>::plan_c2r_2d(N, N, buf.complex(), buf.data(), flags));
  }
  Fftw::save_wisdom(planner());
  for (auto _ : state) {
    r2c.execute();
    c2r.execute();
    benchmark::ClobberMemory();
  }
  set_counters(state, double(n) * n, memory, Fftw::resolve_threads(0),
               std::string(FftwApi<Real>::name) + " r2c+c2r " + std::to_string(N) + "^2 planner=" + std::string(planner_name(planner())));
}

template <class Solver>
void BM_Deposit(benchmark::State& state) {
  const PeakMemory memory;
  Solver solver = make_solver<Solver>(static_cast<int>(state.range(0)));
  const Particles p = workload_particles(solver.cell_count() / 4);
  for (auto _ : state) {
    solver.deposit(p.view());
    benchmark::ClobberMemory();
  }
  state.counters["particles_per_second"] =
      benchmark::Counter(static_cast<double>(p.m.size()), benchmark::Counter::kIsIterationInvariantRate);
  set_counters(state, static_cast<double>(solver.cell_count()), memory, Fftw::resolve_threads(0),
               std::string(solver.name()) + " " + solver.options());
}

template <class Solver>
void BM_Interpolate(benchmark::State& state) {
  const PeakMemory memory;
  Solver solver = make_solver<Solver>(static_cast<int>(state.range(0)));
  const Particles p = workload_particles(solver.cell_count() / 4);
  solver.deposit(p.view());
  solver.solve();
  solver.solve_accelerations();
  std::vector<double> phi(p.points.size());
  std::vector<Vec2> g(p.points.size());
  for (auto _ : state) {
    solver.interpolate(p.points, phi, g);
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["particles_per_second"] =
      benchmark::Counter(static_cast<double>(p.m.size()), benchmark::Counter::kIsIterationInvariantRate);
  set_counters(state, static_cast<double>(solver.cell_count()), memory, Fftw::resolve_threads(0),
               std::string(solver.name()) + " " + solver.options());
}

}  // namespace diskgrav::bench
