// The shared pieces of the stability studies (study_support.hpp).
#include "study_support.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav::study {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void require_at_least(const char* what, long value, long least) {
  if (value < least) throw InputError(fmt::format("{} = {} must be at least {}", what, value, least));
}

void require_positive(const char* what, double value) {
  if (!(std::isfinite(value) && value > 0))
    throw InputError(fmt::format("{} = {} must be positive and finite", what, value));
}

std::vector<double> copy_of(std::span<const double> s) { return {s.begin(), s.end()}; }

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json domain_json(const CylinderDomain& d) {
  return {{"nr", d.plane.nr}, {"nphi", d.plane.nphi},       {"nz", d.nz},       {"hr", d.plane.hr},
          {"hz", d.hz},       {"radius", d.plane.radius()}, {"zmax", d.zmax()}, {"harmonics", d.plane.nphi / 2 + 1}};
}

nlohmann::json plane_error_json(const PlaneError& e) { return {{"l2", number(e.l2)}, {"max", number(e.max)}}; }

}  // namespace diskgrav::study
