// What the `diskgrav stability` studies share: input checks, wall-clock timing, and the JSON of
// their solver domains and errors.
#pragma once
#include <chrono>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "diskgrav/multipole_boundary.hpp"
#include "diskgrav/reference.hpp"

namespace diskgrav::study {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t);

// InputError naming `what` unless value >= least (resp. value finite and > 0).
void require_at_least(const char* what, long value, long least);
void require_positive(const char* what, double value);

std::vector<double> copy_of(std::span<const double> s);

// NaN (no value) as JSON null, so that no output file holds a NaN.
nlohmann::json number(double v);
nlohmann::json domain_json(const CylinderDomain& d);
nlohmann::json plane_error_json(const PlaneError& e);

}  // namespace diskgrav::study
