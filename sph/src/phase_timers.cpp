// Phase timers of an SPH run (phase_timers.hpp).
#include "diskgrav/sph/phase_timers.hpp"

#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav::sph {

void PhaseTimers::add(std::string_view name, double s) {
  for (std::size_t i = 0; i < phases_; ++i)
    if (phase_[i].name == name) {
      phase_[i].seconds += s;
      return;
    }
  // A fixed set of literals reaches here: more than max_phases is a programming error.
  if (phases_ == max_phases) throw SolveError("PhaseTimers: more than " + std::to_string(max_phases) + " phases");
  phase_[phases_++] = {name, s};
}

void PhaseTimers::add(const SolveReport& report) {
  for (std::size_t i = 0; i < report.phases; ++i) add(report.phase[i].name, report.phase[i].seconds);
}

double PhaseTimers::seconds(std::string_view name) const {
  for (std::size_t i = 0; i < phases_; ++i)
    if (phase_[i].name == name) return phase_[i].seconds;
  return 0;
}

double PhaseTimers::total() const {
  double s = 0;
  for (std::size_t i = 0; i < phases_; ++i) s += phase_[i].seconds;
  return s;
}

nlohmann::json PhaseTimers::phases_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < phases_; ++i) j[std::string(phase_[i].name)] = phase_[i].seconds;
  return j;
}

}  // namespace diskgrav::sph
