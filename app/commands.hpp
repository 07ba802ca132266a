// The subcommands of the `diskgrav` program; each registers itself on the CLI11 app and runs when chosen.
#pragma once
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav {

void add_potential_command(CLI::App& app);
void add_accuracy_command(CLI::App& app);
void add_stability_command(CLI::App& app);
void add_sph_command(CLI::App& app);

// Refuses an output that is one of the inputs (option, path; empty: not given) by any path: the same
// name, ./name, a hard link or a symlink (std::filesystem::equivalent). Called before anything is
// opened for writing, since the output's rename would replace the input.
inline void require_distinct_output(const std::string& output,
                                    std::initializer_list<std::pair<const char*, std::string>> inputs) {
  for (const auto& [option, input] : inputs) {
    std::error_code ec;  // either missing: not the same file
    if (!input.empty() && (output == input || std::filesystem::equivalent(output, input, ec)))
      throw InputError(fmt::format("--output {} is the {} file {}; the result would replace it", output, option, input));
  }
}

// Comma-separated list of names, e.g. "paper,lattice"; "all" expands to `all`.
inline std::vector<std::string> split_list(const std::string& s, const std::vector<std::string>& all) {
  if (s == "all") return all;
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find(',', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// A comma-separated list of numbers, each at least `minimum`; a malformed or too small item is a
// one-line InputError naming the option.
template <class T>
std::vector<T> parse_numbers(const std::string& option, const std::string& s, T minimum = std::numeric_limits<T>::lowest()) {
  std::vector<T> out;
  for (const auto& item : split_list(s, {})) {
    std::size_t used = 0;
    T v{};
    try {
      if constexpr (std::is_integral_v<T>)
        v = static_cast<T>(std::stol(item, &used));
      else
        v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size()) throw InputError(fmt::format("{}: '{}' is not a number", option, item));
    if (v < minimum) throw InputError(fmt::format("{}: {} is below the minimum {}", option, item, minimum));
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": no values given");
  return out;
}

}  // namespace diskgrav
