// Polar convolution backend: construction and the solve as its steps (docs/polar-solver.md). The
// grid's operator is in polar_harmonic_operator.hpp (uniform r) or log_polar_convolution.hpp (log r),
// the kernels in polar_kernel.hpp, loading and read-back in polar_load_readback.cpp.
#include "diskgrav/polar_solver.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cylindrical_differences.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"
#include "log_polar_convolution.hpp"
#include "polar_differences.hpp"
#include "polar_harmonic_operator.hpp"

namespace diskgrav {

InnerMass parse_inner_mass(std::string_view name) {
  if (name == "excluded") return InnerMass::excluded;
  if (name == "point-mass") return InnerMass::point_mass;
  throw InputError("unknown inner-mass option '" + std::string(name) + "' (known: excluded, point-mass)");
}
std::string_view inner_mass_name(InnerMass m) { return m == InnerMass::excluded ? "excluded" : "point-mass"; }

std::size_t PolarSolver::memory_bytes(const PolarGrid& grid, const PolarOptions& options) {
  grid.validate();
  const std::size_t threads = Fftw::resolve_threads(options.threads);
  const std::size_t fields = 4 * grid.cells() + 2 * static_cast<std::size_t>(grid.nphi);
  const std::size_t op = grid.is_log() ? LogPolarConvolution::memory_bytes(grid)
                                       : PolarHarmonicOperator::memory_bytes(grid, static_cast<int>(threads));
  return fields * sizeof(double) + op;
}

PolarSolver::PolarSolver(const PolarGrid& grid, const PolarOptions& options) : grid_(grid), options_(options) {
  auto t = PhaseClock::now();
  grid_.validate();
  validate_options();
  require_memory(memory_bytes(grid_, options_), std::string(radial_spacing_name(grid_.spacing)) + " polar grid " +
                                                    std::to_string(grid_.nr) + " x " + std::to_string(grid_.nphi));
  threads_ = Fftw::resolve_threads(options_.threads);
  cos_phi_.resize(grid_.nphi);
  sin_phi_.resize(grid_.nphi);
  for (int k = 0; k < grid_.nphi; ++k) {
    cos_phi_[k] = std::cos(grid_.phic(k));
    sin_phi_[k] = std::sin(grid_.phic(k));
  }
  sigma_ = FftwBuffer(grid_.cells());
  phi_ = FftwBuffer(grid_.cells());
  gr_.assign(grid_.cells(), 0.0);
  gphi_.assign(grid_.cells(), 0.0);
  if (grid_.is_log())
    operator_ = std::make_unique<LogPolarConvolution>(grid_, options_.kernel, threads_, options_.planner);
  else
    operator_ = std::make_unique<PolarHarmonicOperator>(grid_, options_.kernel, threads_, options_.planner);
  setup_seconds_ = lap_seconds(t);
}

PolarSolver::~PolarSolver() = default;

void PolarSolver::validate_options() const {
  options_.kernel.validate();
  if (options_.threads < 0) throw InputError("threads must not be negative (0: all cores)");
  if (grid_.is_log() && options_.kernel.kind == PolarKernel::plummer)
    throw InputError("the constant-eps plummer kernel breaks the log grid's self-similarity: use plummer-rr");
  if (!grid_.is_log() && options_.inner == InnerMass::point_mass)
    throw InputError("inner mass 'point-mass' needs a log-polar grid (the uniform grid has no central hole)");
}

std::string PolarSolver::options() const {
  std::string s = "grid=" + std::string(radial_spacing_name(grid_.spacing));
  if (grid_.is_log()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " r0=%.6g q=%.9g", grid_.r0, grid_.q);
    s += buf;
    s += " inner=" + std::string(inner_mass_name(options_.inner));
  }
  s += " kernel=" + options_.kernel.describe();
  s += " planner=" + std::string(planner_name(options_.planner)) + " threads=" + std::to_string(threads_);
  return s;
}

// The mass inside r0 as a point at the centre: -M_in / r_i at every target point.
void PolarSolver::add_central_mass() {
  if (central_mass_ == 0) return;
  for (int k = 0; k < grid_.nphi; ++k)
    for (int i = 0; i < grid_.nr; ++i) phi_.data()[static_cast<std::size_t>(k) * grid_.nr + i] -= central_mass_ / grid_.rc(i);
}

const SolveReport& PolarSolver::solve() {
  report_.clear();
  solved_ = false;
  operator_->apply(sigma_.data(), phi_.data(), report_);
  auto t = PhaseClock::now();
  add_central_mass();
  for (double v : phi_.span())
    if (!std::isfinite(v)) throw SolveError("polar solve produced a non-finite potential");
  report_.add_phase("finish", lap_seconds(t));
  solved_ = true;
  accel_report_.clear();
  return report_;
}

// g = -grad Phi by second-order differences: the cylindrical solver's on the uniform grid (through the
// axis by regularity), polar_differences.hpp's in ln r on the log grid.
const SolveReport& PolarSolver::solve_accelerations() {
  if (!solved_) throw std::logic_error("solve_accelerations() before solve()");
  accel_report_.clear();
  auto t = PhaseClock::now();
  if (grid_.is_log())
    log_polar_differences(grid_, phi_.data(), gr_.data(), gphi_.data(), threads_);
  else
    cylindrical_differences(grid_.cylindrical(), phi_.data(), gr_.data(), gphi_.data(), threads_);
  accel_report_.add_phase("differences", lap_seconds(t));
  return accel_report_;
}

std::span<const double> PolarSolver::accel(int component) const {
  return component == 0 ? std::span<const double>(gr_) : std::span<const double>(gphi_);
}

}  // namespace diskgrav
