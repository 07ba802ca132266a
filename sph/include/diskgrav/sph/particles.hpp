// SPH particles as structure-of-arrays: the evolved state (positions, velocities, masses, entropy A),
// the quantities the density pass derives from it, and the accelerations of the last force pass. All of
// it goes into a snapshot, so that a restart continues without recomputing anything (bit-exact).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace diskgrav::sph {

struct Particles {
  // Evolved state.
  std::vector<double> x, y, vx, vy, m, entropy;  // entropy A of p* = A sigma^gamma*
  std::vector<std::int64_t> id;                   // stable identity (initial index)
  // Density pass (h is the kernel's support radius, h = eta sqrt(m / sigma)).
  std::vector<double> h, sigma, omega;            // omega: grad-h factor Omega_i
  std::vector<double> pressure, sound, divv, curlv;
  // Force pass: total acceleration, entropy rate, the largest signal velocity seen by each particle,
  // and the gravitational potential at the particle (self-gravity part and central body part).
  std::vector<double> ax, ay, dentropy, vsig, phi_self, phi_central;
  // The Cullen-Dehnen switch (sph.cullen_dehnen): each particle's viscosity coefficient and its
  // div v of the previous force pass (for d(div v)/dt). Zero and unused with the Balsara switch.
  std::vector<double> alpha, divv_old;
  // The boundary rings (boundary_rings.hpp): the radius a held particle is held at (0: not held).
  std::vector<double> held_r;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Keeps the particles with keep[i] != 0, in order (every array).
  void compact(const std::vector<char>& keep);

  // Every per-particle double array with its snapshot name, for I/O that must not forget one.
  // An optional field reads as zeros from a snapshot written before it existed.
  struct Field {
    const char* name;
    std::vector<double> Particles::*member;
    bool optional = false;
  };
  static const std::vector<Field>& fields();
};

}  // namespace diskgrav::sph
