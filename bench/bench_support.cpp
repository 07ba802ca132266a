#include "bench_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string_view>

#include "diskgrav/memory.hpp"
#include "diskgrav/provenance.hpp"
#include "diskgrav/solver_factory.hpp"

namespace diskgrav::bench {

namespace {
std::string& planner_flag() {
  static std::string s;
  return s;
}
int& max_n_flag() {
  static int n = 0;
  return n;
}
}  // namespace

Planner planner() {
  if (!planner_flag().empty()) return parse_planner(planner_flag());
  const char* p = std::getenv("DISKGRAV_PLANNER");
  return parse_planner(p && *p ? p : "measure");
}

int max_n(int fallback) { return max_n_flag() > 0 ? max_n_flag() : fallback; }

void parse_flags(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a.rfind("--planner=", 0) == 0) {
      planner_flag() = std::string(a.substr(10));
      parse_planner(planner_flag());  // a bad name fails here, before any benchmark runs
    } else if (a.rfind("--max-n=", 0) == 0) {
      max_n_flag() = std::atoi(argv[i] + 8);
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
}

PeakMemory::PeakMemory() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

std::size_t PeakMemory::peak_bytes() const { return peak_rss_bytes(); }

void set_counters(benchmark::State& state, double cells, const PeakMemory& memory, int threads,
                  const std::string& options) {
  state.counters["cells_per_second"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_bytes"] = static_cast<double>(memory.peak_bytes());
  // Not "threads": Google Benchmark's JSON has its own field of that name (its benchmark threads).
  state.counters["solver_threads"] = threads;
  state.SetLabel(options);
}

int run(int argc, char** argv, void (*register_benchmarks)()) {
  try {
    parse_flags(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 2;
  }
  // Provenance (docs/design.md "Files") as context strings of Google Benchmark's own JSON.
  const nlohmann::json provenance = to_json(collect_provenance(Fftw::resolve_threads(0)));
  for (const auto& [key, value] : provenance.items())
    benchmark::AddCustomContext("diskgrav_" + key, value.is_string() ? value.get<std::string>() : value.dump());
  benchmark::AddCustomContext("diskgrav_planner", std::string(planner_name(planner())));
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace diskgrav::bench
