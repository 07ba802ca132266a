// What a solve reports: wall seconds split into phases, iterations, final residual, convergence.
// Fixed capacity, owned by the solver and overwritten by each solve, so reporting allocates nothing.
#pragma once
#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace diskgrav {

using PhaseClock = std::chrono::steady_clock;
// Seconds from t to now, and t moved on to now: the time of the phase just finished.
inline double lap_seconds(PhaseClock::time_point& t) {
  const auto now = PhaseClock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

struct PhaseTime {
  std::string_view name;  // a literal such as "forward-fft"
  double seconds = 0;
};

struct SolveReport {
  static constexpr std::size_t max_phases = 8;
  std::array<PhaseTime, max_phases> phase{};
  std::size_t phases = 0;
  double seconds = 0;       // wall seconds of the whole solve
  long iterations = 0;      // 0 for direct methods
  double residual = 0;      // final relative residual (0 for direct methods)
  bool converged = true;

  void clear() { *this = SolveReport{}; }
  void add_phase(std::string_view name, double s) {
    if (phases < max_phases) phase[phases++] = {name, s};
    seconds += s;
  }
  double phase_seconds(std::string_view name) const {
    for (std::size_t i = 0; i < phases; ++i)
      if (phase[i].name == name) return phase[i].seconds;
    return 0;
  }
};

}  // namespace diskgrav
