// The densities of the warm-start study's cases (docs/stability.md): the `clumps` disk turned by one
// cell or 0.01 rad, with one clump grown, or with six new clumps, before and after the change.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"

namespace diskgrav::study {

// rotate-cell, rotate-0.01, grow-clump, new-clumps (warm_start_case_names()).
std::vector<std::string> case_names();

// The density before and after the change of one warm-start case.
struct Change {
  std::string description;
  std::unique_ptr<AnalyticDisk> before, after;
};

// `clumps` is the `clumps` disk, `unit` the `gaussian` disk (scaled into the clumps), `g` the cylinder
// (rotate-cell turns by its hphi). InputError for a name not in case_names().
Change make_change(const std::string& name, const AnalyticDisk& clumps, const AnalyticDisk& unit,
                   const CylindricalGrid& g);

}  // namespace diskgrav::study
