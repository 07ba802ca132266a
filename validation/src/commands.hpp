// The subcommands of the `diskgrav` program; each registers itself on the CLI11 app and runs when chosen.
#pragma once
#include <CLI/CLI.hpp>

namespace diskgrav {

void add_potential_command(CLI::App& app);
void add_accuracy_command(CLI::App& app);
void add_stability_command(CLI::App& app);

// Comma-separated list of names, e.g. "paper,lattice"; "all" expands to `all`.
std::vector<std::string> split_list(const std::string& s, const std::vector<std::string>& all);

}  // namespace diskgrav
