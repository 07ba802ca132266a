// The time series of a run: the restart merge and the ring growth rates.
#include "diskgrav/sph/time_series.hpp"

#include <cmath>
#include <fstream>

namespace diskgrav::sph {

EarlierSeries read_earlier_series(const std::filesystem::path& file, std::int64_t step, nlohmann::json& initial) {
  EarlierSeries kept;
  if (!std::filesystem::exists(file)) return kept;
  std::ifstream in(file);
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  if (!old.is_object()) return kept;
  if (old.contains("records"))
    for (const auto& r : old["records"])
      if (r.value("step", std::int64_t{-1}) <= step) kept.records.push_back(r);
  if (old.contains("initial") && old["initial"].is_object()) {
    nlohmann::json first = old["initial"];
    first.update(initial);
    initial = std::move(first);
  }
  if (old.contains("timing") && old["timing"].is_array()) kept.timing = old["timing"];
  return kept;
}

std::vector<nlohmann::json> ring_growth_rates(const nlohmann::json& records, const nlohmann::json& record,
                                              std::size_t rings, double time) {
  std::vector<nlohmann::json> rates;
  for (std::size_t k = 0; k < rings; ++k) {
    nlohmann::json g = nullptr;
    if (!records.empty()) {
      const double a0 = records.back()["ring_amplitude"][k], a1 = record["ring_amplitude"][k];
      const double t0 = records.back()["time"];
      if (a0 > 0 && a1 > 0 && time > t0) g = std::log(a1 / a0) / (time - t0);
    }
    rates.push_back(g);
  }
  return rates;
}

}  // namespace diskgrav::sph
