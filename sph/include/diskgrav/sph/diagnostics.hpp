// Diagnostics of an SPH disk at one output time, as a JSON record (issue 4 "Diagnostics"):
// azimuthally averaged sigma(r) (RadialProfile), each ring's amplitude (peak sigma(r)
// within half a width of its centre minus the unperturbed profile there), Fourier amplitudes
// |sum m e^{-i m phi}| / sum m for m = 1..16 in radial bins, clumps (particles whose SPH sigma exceeds a
// threshold and is the largest within their support), mass / momentum / angular momentum / energy
// budgets with what was removed, and the Jeans length lambda_J = c^2 / (G sigma) in grid cells with
// c^2 = T* = p*/sigma (the paper's choice, docs/method.md §3; adiabatic waves see gamma* T*).
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "diskgrav/sph/gravity_coupling.hpp"
#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/initial_conditions.hpp"
#include "diskgrav/sph/particles.hpp"
#include "diskgrav/sph/scene.hpp"

namespace diskgrav::sph {

struct Budget {
  double mass = 0, px = 0, py = 0, lz = 0, kinetic = 0, thermal = 0, potential = 0;
  double energy() const { return kinetic + thermal + potential; }
};

// Totals over the particles (self-gravity energy counted half: sum m (phi_self / 2 + phi_central)).
Budget particle_budget(const Particles& p, const Hydro& hydro);

// Bins of equal width on [0, r_max]. sigma: the azimuthal mean of the SPH field
// sigma(x) = sum_j m_j W(|x - x_j|, h_j) on 256 points of each bin's central circle (smooth even where
// the initial rings of particles alias with the bins); sigma_mass: the annulus's mass over its area.
struct RadialProfile {
  std::vector<double> r, sigma, sigma_mass;
};
RadialProfile azimuthal_average(const Particles& p, double r_max, int bins);

// The flow in the same bins, mass-weighted over the particles of each bin: v_phi, v_r (the mass flux is
// 2 pi r sigma v_r) and T* = p*/sigma; the motions about the bin's mean flow, their dispersion
// sqrt(<dv_r^2 + dv_phi^2>) and Reynolds stress <dv_r dv_phi> (alpha = <dv_r dv_phi> / T*); and the
// torque of the forces on the bin's particles, sum m (x a_y - y a_x) from the accelerations of the last
// force pass. The SPH pair forces are central, so the torque summed over every bin inside r is the
// angular momentum per unit time that pressure, viscosity and self-gravity carry out through r
// (the central body's force has none). Empty bins hold 0.
struct FlowProfile {
  std::vector<double> vphi, vr, temperature, dispersion, reynolds, torque;
};
FlowProfile flow_profile(const Particles& p, double r_max, int bins);

// Peak of sigma(r) within width/2 of each centre minus the unperturbed Maclaurin sigma there.
std::vector<double> ring_amplitudes(const RadialProfile& prof, const DiskModel& disk);

class Diagnostics {
 public:
  Diagnostics(const Scene& scene, const DiskModel& disk) : scene_(scene), disk_(disk) {}
  // The record of one output (the run adds step, gravity iterations, drift and ring growth rates).
  nlohmann::json record(const Particles& p, const Hydro& hydro, const GravityCoupling& gravity,
                        const Tally& accreted, const Tally& lost, double time) const;
  // Fixed-binning axes of the series.
  nlohmann::json axes() const;

 private:
  int clumps(const Particles& p) const;
  Scene scene_;
  DiskModel disk_;
};

}  // namespace diskgrav::sph
