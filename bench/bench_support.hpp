// What every diskgrav benchmark shares: the planner and size limit from the command line or the
// environment, the peak resident memory of one benchmark on its own, and the common counters.
#pragma once
#include <benchmark/benchmark.h>

#include <cstddef>
#include <string>

#include "diskgrav/fftw.hpp"

namespace diskgrav::bench {

// Planner for every plan: --planner=NAME, else $DISKGRAV_PLANNER, else measure.
Planner planner();
// Largest size registered: --max-n=N, else the executable's default (large sizes behind the flag).
int max_n(int fallback);
// Strips this suite's own flags (--planner=, --max-n=) from argv before Google Benchmark sees it.
void parse_flags(int& argc, char** argv);

// The process's peak resident set only grows; writing "5" to /proc/self/clear_refs resets it to the
// current resident set (Linux >= 4.0), so each benchmark's peak is its own: construct a PeakMemory
// before the benchmark allocates, read it after.
class PeakMemory {
 public:
  PeakMemory();
  std::size_t peak_bytes() const;
};

// Counters every benchmark carries: cells per second (iteration-invariant rate), peak resident bytes,
// solver_threads; the solver's option string (kernel or method, planner, threads) goes into the label.
void set_counters(benchmark::State& state, double cells, const PeakMemory& memory, int threads,
                  const std::string& options);

// Google Benchmark's main, with this suite's flags and the build's provenance in the JSON context.
int run(int argc, char** argv, void (*register_benchmarks)());

}  // namespace diskgrav::bench
