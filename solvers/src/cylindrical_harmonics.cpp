// The cylindrical solver's harmonics for the studies of omega and warm starts: each one's omega, status
// and owner, the solve control, and the warm state.
#include <algorithm>
#include <string>

#include "cylindrical_harmonic.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {

int CylindricalSolver::harmonic_count() const { return nharm_; }

void CylindricalSolver::require_harmonic(int m) const {
  if (m < 0 || m >= nharm_)
    throw InputError("harmonic m = " + std::to_string(m) + " is outside 0 .. " + std::to_string(nharm_ - 1));
}

double CylindricalSolver::omega(int m) const {
  require_harmonic(m);
  return harmonics_[m].omega;
}
double CylindricalSolver::jacobi_radius(int m) const {
  require_harmonic(m);
  return harmonics_[m].rho_jacobi;
}
double CylindricalSolver::optimal_omega(int m) const {
  require_harmonic(m);
  return harmonics_[m].optimal_omega;
}
const HarmonicStatus& CylindricalSolver::harmonic_status(int m) const {
  require_harmonic(m);
  return harmonics_[m].status;
}
int CylindricalSolver::harmonic_owner(int m) const {
  require_harmonic(m);
  return owner_[m];
}

void CylindricalSolver::set_omega(int m, double omega) {
  require_harmonic(m);
  if (!(omega > 0 && omega < 2))
    throw InputError("omega = " + format_number(omega) + " is outside (0, 2), where SOR converges");
  harmonics_[m].omega = omega;
}

void CylindricalSolver::set_control(const SolveControl& control) {
  control.validate();
  control_ = control;
}

void CylindricalSolver::reset_solution() {
  for (Harmonic& h : harmonics_) std::fill_n(h.x.data(), h.x.size(), 0.0);
}

std::size_t CylindricalSolver::warm_state_size() const {
  std::size_t n = 0;
  for (const Harmonic& h : harmonics_) n += h.x.size();
  return n;
}

void CylindricalSolver::copy_warm_state(std::span<double> out) const {
  if (out.size() != warm_state_size()) throw InputError("warm state: wrong output length");
  double* o = out.data();
  for (const Harmonic& h : harmonics_) o = std::copy_n(h.x.data(), h.x.size(), o);
}

void CylindricalSolver::set_warm_state(std::span<const double> state) {
  if (state.size() != warm_state_size())
    throw InputError("warm state has " + std::to_string(state.size()) + " values, the solver needs " +
                     std::to_string(warm_state_size()));
  const double* s = state.data();
  for (Harmonic& h : harmonics_) {
    std::copy_n(s, h.x.size(), h.x.data());
    s += h.x.size();
  }
}

}  // namespace diskgrav
