// Diagnostics of one output: profiles, ring amplitudes, Fourier modes, clumps, budgets, Jeans cells.
#include "diskgrav/sph/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "diskgrav/sph/kernel.hpp"
#include "diskgrav/sph/neighbours.hpp"

namespace diskgrav::sph {

Budget particle_budget(const Particles& p, const Hydro& hydro) {
  Budget b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.m[i];
    b.mass += m;
    b.px += m * p.vx[i];
    b.py += m * p.vy[i];
    b.lz += m * (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]);
    b.kinetic += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    b.thermal += m * hydro.specific_energy(p, i);
    b.potential += m * (0.5 * p.phi_self[i] + p.phi_central[i]);
  }
  return b;
}

RadialProfile azimuthal_average(const Particles& p, double r_max, int bins) {
  RadialProfile prof;
  const double dr = r_max / bins;
  prof.r.resize(bins);
  prof.sigma.assign(bins, 0.0);
  prof.sigma_mass.assign(bins, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int k = static_cast<int>(std::hypot(p.x[i], p.y[i]) / dr);
    if (k < bins) prof.sigma_mass[k] += p.m[i];
  }
  for (int k = 0; k < bins; ++k) {
    prof.r[k] = (k + 0.5) * dr;
    prof.sigma_mass[k] /= std::numbers::pi * dr * dr * ((k + 1.0) * (k + 1.0) - 1.0 * k * k);
  }
  if (p.size() == 0) return prof;
  // The SPH field sigma(x) = sum_j m_j W(|x - x_j|, h_j) on `angles` points of each bin's circle.
  CellList cells;
  cells.build(p.x, p.y, p.h, *std::max_element(p.h.begin(), p.h.end()) / 2);
  constexpr int angles = 256;
#pragma omp parallel
  {
    std::vector<std::size_t> nb;
#pragma omp for schedule(dynamic, 4)
    for (int k = 0; k < bins; ++k) {
      double sum = 0;
      for (int a = 0; a < angles; ++a) {
        const double phi = 2 * std::numbers::pi * (a + 0.5) / angles;
        const double x = prof.r[k] * std::cos(phi), y = prof.r[k] * std::sin(phi);
        nb.clear();
        cells.query(x, y, 0.0, true, nb);
        for (std::size_t j : nb) sum += p.m[j] * WendlandC2::w(std::hypot(x - p.x[j], y - p.y[j]), p.h[j]);
      }
      prof.sigma[k] = sum / angles;
    }
  }
  return prof;
}

FlowProfile flow_profile(const Particles& p, double r_max, int bins) {
  FlowProfile f;
  for (auto* v : {&f.vphi, &f.vr, &f.temperature, &f.dispersion, &f.reynolds, &f.torque}) v->assign(bins, 0.0);
  std::vector<double> mass(bins, 0.0);
  // Each particle's bin (bins: outside, or at the origin) and its r.
  auto bin = [&](std::size_t i, double& r) {
    r = std::hypot(p.x[i], p.y[i]);
    return r > 0 ? std::min(static_cast<int>(r / r_max * bins), bins) : bins;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    double r;
    const int k = bin(i, r);
    if (k >= bins) continue;
    mass[k] += p.m[i];
    f.vphi[k] += p.m[i] * (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]) / r;
    f.vr[k] += p.m[i] * (p.x[i] * p.vx[i] + p.y[i] * p.vy[i]) / r;
    f.temperature[k] += p.m[i] * p.pressure[i] / p.sigma[i];
    f.torque[k] += p.m[i] * (p.x[i] * p.ay[i] - p.y[i] * p.ax[i]);
  }
  for (int k = 0; k < bins; ++k)
    if (mass[k] > 0)
      for (auto* v : {&f.vphi, &f.vr, &f.temperature}) (*v)[k] /= mass[k];
  // The motions about each bin's mean flow.
  for (std::size_t i = 0; i < p.size(); ++i) {
    double r;
    const int k = bin(i, r);
    if (k >= bins) continue;
    const double dvr = (p.x[i] * p.vx[i] + p.y[i] * p.vy[i]) / r - f.vr[k];
    const double dvphi = (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]) / r - f.vphi[k];
    f.dispersion[k] += p.m[i] * (dvr * dvr + dvphi * dvphi);
    f.reynolds[k] += p.m[i] * dvr * dvphi;
  }
  for (int k = 0; k < bins; ++k)
    if (mass[k] > 0) {
      f.dispersion[k] = std::sqrt(f.dispersion[k] / mass[k]);
      f.reynolds[k] /= mass[k];
    }
  return f;
}

std::vector<double> ring_amplitudes(const RadialProfile& prof, const DiskModel& disk) {
  std::vector<double> a;
  for (double c : disk.centres) {
    double peak = 0;
    for (std::size_t k = 0; k < prof.r.size(); ++k)
      if (std::abs(prof.r[k] - c) <= disk.width / 2) peak = std::max(peak, prof.sigma[k]);
    a.push_back(peak - disk.unperturbed(c));
  }
  return a;
}

int Diagnostics::clumps(const Particles& p) const {
  CellList cells;
  cells.build(p.x, p.y, p.h, scene_.disk.radius / 64);
  int count = 0;
  std::vector<std::size_t> nb;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.sigma[i] <= scene_.diagnostics.clump_sigma) continue;
    nb.clear();
    cells.query(p.x[i], p.y[i], p.h[i], false, nb);
    bool peak = true;
    for (std::size_t j : nb)
      if (j != i && (p.sigma[j] > p.sigma[i] || (p.sigma[j] == p.sigma[i] && p.id[j] < p.id[i]))) {
        peak = false;
        break;
      }
    count += peak;
  }
  return count;
}

nlohmann::json Diagnostics::axes() const {
  const RadialProfile prof = azimuthal_average(Particles{}, scene_.diagnostics.r_max, static_cast<int>(scene_.diagnostics.bins));
  std::vector<double> fr(scene_.diagnostics.fourier_bins), unperturbed;
  for (std::size_t k = 0; k < fr.size(); ++k) fr[k] = (k + 0.5) * scene_.diagnostics.r_max / scene_.diagnostics.fourier_bins;
  for (double r : prof.r) unperturbed.push_back(disk_.unperturbed(r));
  return {{"r", prof.r}, {"sigma_unperturbed", unperturbed}, {"fourier_r", fr}, {"ring_centres", disk_.centres},
          {"fourier_m", "1..16"},
          {"jeans_c2", "T* = p*/sigma (the paper's Jeans length lambda_J = T*/(G sigma)); adiabatic waves see gamma* T*"}};
}

namespace {

// Fourier amplitudes |sum m e^{-i m phi}| / (bin mass) of the mass distribution per radial bin of
// [0, r_max), m = 1..16.
nlohmann::json fourier_amplitudes(const Particles& p, double r_max, int fb) {
  constexpr int modes = 16;
  std::vector<std::vector<std::complex<double>>> c(fb, std::vector<std::complex<double>>(modes, 0.0));
  std::vector<double> bin_mass(fb, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]), phi = std::atan2(p.y[i], p.x[i]);
    const int k = static_cast<int>(r / r_max * fb);
    if (k < fb) {
      bin_mass[k] += p.m[i];
      for (int m = 1; m <= modes; ++m) c[k][m - 1] += p.m[i] * std::polar(1.0, -m * phi);
    }
  }
  nlohmann::json fourier = nlohmann::json::array();
  for (int k = 0; k < fb; ++k) {
    std::vector<double> a(modes, 0.0);
    if (bin_mass[k] > 0)
      for (int m = 0; m < modes; ++m) a[m] = std::abs(c[k][m]) / bin_mass[k];
    fourier.push_back(a);
  }
  return fourier;
}

// The Jeans length c^2 / sigma (c^2 = T* = p*/sigma) in grid cells: its minimum (null without a grid)
// and the fraction of particles below 4 cells.
nlohmann::json jeans_cells(const Particles& p, const GravityCoupling& gravity) {
  double jeans_min = INFINITY;
  std::size_t below = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double cell = gravity.cell_size(p.x[i], p.y[i]);
    if (cell > 0) {
      const double cells = p.pressure[i] / (p.sigma[i] * p.sigma[i]) / cell;
      jeans_min = std::min(jeans_min, cells);
      below += cells < 4;
    }
  }
  return {{"min", std::isfinite(jeans_min) ? nlohmann::json(jeans_min) : nlohmann::json(nullptr)},
          {"fraction_below_4", p.size() ? static_cast<double>(below) / p.size() : 0.0}};
}

// The spread of a per-particle quantity: min, median, 90th percentile, max (null without particles).
nlohmann::json spread(std::vector<double> v) {
  if (v.empty()) return nlohmann::json(nullptr);
  std::sort(v.begin(), v.end());
  return nlohmann::json{{"min", v.front()}, {"median", v[v.size() / 2]}, {"p90", v[v.size() * 9 / 10]}, {"max", v.back()}};
}

nlohmann::json tally_json(const Tally& t) {
  return nlohmann::json{{"count", t.count}, {"mass", t.mass}, {"px", t.px}, {"py", t.py}, {"lz", t.lz}, {"energy", t.energy}};
}

// Mass, momentum, angular momentum and energy: on the particles, removed, and their totals.
void add_conservation(nlohmann::json& r, const Budget& b, const Tally& accreted, const Tally& lost) {
  const double removed_energy = accreted.energy + lost.energy;
  r["mass"] = {{"particles", b.mass}, {"accreted", accreted.mass}, {"lost", lost.mass},
               {"total", b.mass + accreted.mass + lost.mass}};
  r["momentum"] = {{"px", b.px + accreted.px + lost.px}, {"py", b.py + accreted.py + lost.py},
                   {"px_particles", b.px}, {"py_particles", b.py}};
  r["angular_momentum"] = {{"particles", b.lz}, {"accreted", accreted.lz}, {"lost", lost.lz},
                           {"total", b.lz + accreted.lz + lost.lz}};
  r["energy"] = {{"kinetic", b.kinetic}, {"thermal", b.thermal}, {"potential", b.potential},
                 {"removed", removed_energy}, {"total", b.energy() + removed_energy}};
  r["accreted"] = tally_json(accreted);
  r["lost"] = tally_json(lost);
}

}  // namespace

nlohmann::json Diagnostics::record(const Particles& p, const Hydro& hydro, const GravityCoupling& gravity,
                                   const Tally& accreted, const Tally& lost, double time) const {
  const DiagnosticsSection& d = scene_.diagnostics;
  const RadialProfile prof = azimuthal_average(p, d.r_max, static_cast<int>(d.bins));
  const FlowProfile flow = flow_profile(p, d.r_max, static_cast<int>(d.bins));
  nlohmann::json r = {
      {"time", time},
      {"particles", p.size()},
      {"sigma_r", prof.sigma},
      {"sigma_r_mass", prof.sigma_mass},
      {"vphi_r", flow.vphi},
      {"temperature_r", flow.temperature},
      {"vr_r", flow.vr},
      {"dispersion_r", flow.dispersion},
      {"reynolds_r", flow.reynolds},
      {"torque_r", flow.torque},
      {"ring_amplitude", ring_amplitudes(prof, disk_)},
      {"fourier", fourier_amplitudes(p, d.r_max, static_cast<int>(d.fourier_bins))},
      {"clumps", clumps(p)},
      {"jeans_cells", jeans_cells(p, gravity)},
      {"smoothing_support", spread(p.h)},
  };
  add_conservation(r, particle_budget(p, hydro), accreted, lost);
  if (hydro.params().cullen_dehnen) r["viscosity_alpha"] = spread(p.alpha);
  return r;
}

}  // namespace diskgrav::sph
