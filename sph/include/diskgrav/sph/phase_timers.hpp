// The SPH run's own phase timers (issue 4, Speed): wall seconds summed per named phase over the steps
// of one process's piece of a run (a restart starts a new piece), and the particle updates done, so
// that a run reports where its time went and its particle updates per second. Fixed capacity and
// literal names, so timing a step allocates nothing.
#pragma once
#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string_view>

#include "diskgrav/solve_report.hpp"

namespace diskgrav::sph {

class PhaseTimers {
 public:
  static constexpr std::size_t max_phases = 24;

  // Adds s to the phase `name` (a literal); a new name is appended, in the order of first use.
  void add(std::string_view name, double s);
  // Adds every phase of a solver's report under its own name.
  void add(const SolveReport& report);
  double seconds(std::string_view name) const;
  double total() const;  // of every phase
  // One step done on `particles` particles.
  void count_step(std::size_t particles) { updates_ += static_cast<double>(particles); }
  double particle_updates() const { return updates_; }
  // {"name": seconds, ...}.
  nlohmann::json phases_json() const;

 private:
  std::array<PhaseTime, max_phases> phase_{};
  std::size_t phases_ = 0;
  double updates_ = 0;
};

}  // namespace diskgrav::sph
