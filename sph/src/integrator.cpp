// KDK leapfrog and the global time-step criteria.
#include "diskgrav/sph/integrator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav::sph {

void StepCriteria::validate() const {
  for (auto [name, v] : {std::pair{"sph.courant", courant}, {"sph.force_factor", force}, {"run.dt_max", dt_max}})
    if (!std::isfinite(v) || v <= 0) throw InputError(fmt::format("{} = {} must be positive", name, v));
}

double next_time_step(const Particles& p, const StepCriteria& c) {
  double dt = c.dt_max;
  const std::size_t n = p.size();
#pragma omp parallel for reduction(min : dt) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.vsig[i] > 0) dt = std::min(dt, c.courant * p.h[i] / p.vsig[i]);
    const double a = std::hypot(p.ax[i], p.ay[i]);
    if (a > 0) dt = std::min(dt, c.force * std::sqrt(p.h[i] / a));
  }
  if (!(dt > 0) || !std::isfinite(dt)) throw SolveError(fmt::format("time step {} is not positive", dt));
  return dt;
}

void Leapfrog::step(Particles& p, double dt, const std::function<void()>& after_drift, const std::function<void()>& forces) {
  const double half = 0.5 * dt;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.vx[i] += half * p.ax[i];
    p.vy[i] += half * p.ay[i];
    p.entropy[i] += half * p.dentropy[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.h[i] *= std::exp(half * p.divv[i]);  // predicted h: sigma ~ h^-2 and d sigma / dt = -sigma div v
  }
  after_drift();
  // Keep the half-step values; predict to the full step for the force pass.
  const std::size_t m = p.size();
  vx_.assign(p.vx.begin(), p.vx.end());
  vy_.assign(p.vy.begin(), p.vy.end());
  a_.assign(p.entropy.begin(), p.entropy.end());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    p.vx[i] += half * p.ax[i];
    p.vy[i] += half * p.ay[i];
    p.entropy[i] = a_[i] + half * p.dentropy[i];
  }
  forces();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    p.vx[i] = vx_[i] + half * p.ax[i];
    p.vy[i] = vy_[i] + half * p.ay[i];
    p.entropy[i] = a_[i] + half * p.dentropy[i];
  }
}

}  // namespace diskgrav::sph
