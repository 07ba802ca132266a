// The time series of a run (out/diagnostics.json, docs/sph.md): what a restart keeps of the series an
// earlier run wrote into the same folder, and the ring growth rates between successive records.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace diskgrav::sph {

// The series written before into the folder of a run restarted at step `step`: its records up to that
// step, and the timing pieces of the earlier calls, all of them (timing is not state: the steps a piece
// took past the restart point were run, whatever became of them). Empty arrays without a readable file.
struct EarlierSeries {
  nlohmann::json records = nlohmann::json::array(), timing = nlohmann::json::array();
};
// Also merges the earlier t = 0 block (rings, particles, clamped fraction), which a snapshot does not
// hold all of, under `initial`: the restart's own keys (restarted_from_time) win.
EarlierSeries read_earlier_series(const std::filesystem::path& file, std::int64_t step, nlohmann::json& initial);

// Growth rate of each of `rings` ring amplitudes since the last of `records`: ln(A / A_prev) /
// (t - t_prev), null where either amplitude is not positive or time has not moved (or no record yet).
std::vector<nlohmann::json> ring_growth_rates(const nlohmann::json& records, const nlohmann::json& record,
                                              std::size_t rings, double time);

}  // namespace diskgrav::sph
