// The SPH gas dynamics of the thin disk (docs/method.md §1) in the grad-h ("conservative") formulation of
// Springel & Hernquist (2002) with the entropy A of p* = A sigma^gamma* as thermal variable:
//   density:   sigma_i = sum_j m_j W(r_ij, h_i),  h_i = eta sqrt(m_i / sigma_i)   (solved per particle)
//              Omega_i = 1 + h_i / (2 sigma_i) sum_j m_j dW(r_ij, h_i)/dh          (2D grad-h term)
//   momentum:  dv_i/dt = -sum_j m_j [P_i / (Omega_i sigma_i^2) grad_i W(h_i) + P_j / (Omega_j sigma_j^2)
//              grad_i W(h_j) + Pi_ij grad_i Wbar_ij]
//   viscosity: Pi_ij = -(alpha_ij / 2) v_sig w_ij / sigmabar_ij for approaching pairs (w_ij < 0),
//              v_sig = c_i + c_j - 3 w_ij (Monaghan 1997), alpha_ij = alpha (f_i + f_j) / 2 with the
//              Balsara (1995) switch f = |div v| / (|div v| + |curl v| + 1e-4 c / h); or, with
//              cullen_dehnen, alpha_ij = (alpha_i + alpha_j) / 2 of each particle's own coefficient
//   switch:    Cullen & Dehnen (2010): alpha_i rises at once to
//              alpha_loc = alpha h^2 A / (v^2 + h^2 A), A = xi max(-d(div v)/dt, 0), where compression
//              grows, and decays towards it on tau = h / (2 l v), l = 0.05, where it does not (v: half
//              the particle's largest signal velocity); their limiter
//              xi = |2 (1 - R)^4 div v|^2 / (|2 (1 - R)^4 div v|^2 + S:S), with S the traceless symmetric
//              velocity gradient and R = sum_j sign(div v_j) m_j W_ij / sigma_i, keeps it off in shear.
//              d(div v)/dt is the change of div v since the last force pass over the step.
//   heating:   dA_i/dt = (gamma - 1) / (2 sigma_i^(gamma-1)) sum_j m_j Pi_ij v_ij . grad_i Wbar_ij
//   integral_gradients (Garcia-Senz, Cabezon & Escartin 2012; Rosswog 2015): grad_i W(h_i) / Omega_i
//              becomes G_ij(h_i) = C_i (r_j - r_i) W(r_ij, h_i), with the 2x2 matrix
//              C_i = [sum_j (m_j / sigma_j) (r_j - r_i) (r_j - r_i)^T W(r_ij, h_i)]^-1, and grad_i W(h_j)
//              / Omega_j becomes -G_ji(h_j) = C_j (r_j - r_i) W(r_ij, h_j); grad Wbar their mean. The
//              gradient of a linear field is then exact on any particle order (the kernel gradient's
//              zeroth-order error E0 is gone); the pair forces stay antisymmetric (momentum exact) but
//              are not central, so angular momentum and (with the entropy variable) energy are
//              conserved only to the accuracy of the gradients.
// h is the kernel's support radius (kernel.hpp). Threads (OpenMP) run over particles; every sum is a
// gather in a fixed neighbour order, so results do not depend on the thread count.
#pragma once
#include <cstddef>
#include <vector>

#include "diskgrav/sph/neighbours.hpp"
#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

struct HydroParams {
  double gamma = 1.667;  // gamma*
  double eta = 3.0;      // h = eta sqrt(m / sigma): about pi eta^2 = 28 neighbours
  double alpha = 1.0;    // viscosity coefficient (Monaghan 1997 signal-velocity form)
  bool balsara = true;   // Balsara switch on alpha
  bool cullen_dehnen = false;  // per-particle alpha (Cullen & Dehnen 2010), in place of Balsara's
  bool integral_gradients = false;  // forces from the integral approximation (Garcia-Senz et al. 2012)
  bool viscosity = true; // off only to set up an initial equilibrium without shocks

  void validate() const;  // InputError naming the bad parameter
};

class Hydro {
 public:
  explicit Hydro(const HydroParams& params) : params_(params) { params_.validate(); }
  const HydroParams& params() const { return params_; }

  // Solves h and sigma of every particle (starting from the current h, which must be > 0), then
  // Omega, p*, c, div v and curl v. Rebuilds the cell list. Returns the Newton iterations of the
  // slowest particle.
  int density(Particles& p);
  // The Cullen-Dehnen switch: each particle's alpha after a step of dt, from the div v of density()
  // at the new positions against divv_old, and the signal velocities of the last force pass. dt = 0
  // (a start) sets alpha to 0 and only records div v. Does nothing unless cullen_dehnen.
  void viscosity_switch(Particles& p, double dt);
  // Pressure and viscous accelerations into ax, ay (overwritten), dA/dt into dentropy, the largest
  // signal velocity of each particle into vsig. Needs density() at the current positions (and
  // viscosity_switch() after it, with cullen_dehnen).
  void forces(Particles& p);

  // Internal energy per unit mass u = A sigma^(gamma-1) / (gamma - 1).
  double specific_energy(const Particles& p, std::size_t i) const;

 private:
  // C_i of integral_gradients (xx, xy, yy), refilled by each force pass.
  void gradient_matrices(const Particles& p);

  HydroParams params_;
  CellList cells_;
  std::vector<double> cxx_, cxy_, cyy_;
};

}  // namespace diskgrav::sph
