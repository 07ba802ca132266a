// Kick-drift-kick leapfrog with one global, adaptive time step (all particles share dt and gravity is
// recomputed for everyone every step). Velocities and entropies used by the force pass at the end of a
// step are predicted to the full step, v* = v_{n+1/2} + a_n dt/2, so viscosity and div v see the
// current velocity field; the closing kick uses the new accelerations.
#pragma once
#include <functional>
#include <vector>

#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

struct StepCriteria {
  double courant = 0.3;       // dt <= C h_i / v_sig,i (v_sig includes the viscous signal velocity)
  double force = 0.25;        // dt <= F sqrt(h_i / |a_i|)
  double dt_max = 0.01;       // never longer
  void validate() const;
};

// The largest admissible global step for the current accelerations and signal velocities.
double next_time_step(const Particles& p, const StepCriteria& c);

// The KDK step, with the half-step velocities and entropies kept in buffers made once and reused (no
// allocation per step once the particle count has been reached).
class Leapfrog {
 public:
  // One step of length dt. after_drift runs on the drifted positions (removal of particles); forces
  // recomputes ax, ay, dentropy (and what they depend on) at the drifted positions.
  void step(Particles& p, double dt, const std::function<void()>& after_drift, const std::function<void()>& forces);

 private:
  std::vector<double> vx_, vy_, a_;  // v and A at the half step, while the force pass sees the predicted ones
};

}  // namespace diskgrav::sph
