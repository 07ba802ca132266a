// SPH density (h solved per particle by Newton's method on sigma(h) = m eta^2 / h^2) and forces
// (pressure, signal-velocity viscosity with the Balsara or the Cullen-Dehnen switch, viscous heating
// of A; kernel gradients or the integral approximation's, hydro.hpp).
#include "diskgrav/sph/hydro.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/sph/kernel.hpp"

namespace diskgrav::sph {

void HydroParams::validate() const {
  // Named by their scene keys (docs/sph.md); the scene's [sph] section is checked here.
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0) throw InputError(fmt::format("{} = {} must be positive", name, v));
  };
  positive("disk.gamma - 1", gamma - 1);
  positive("sph.eta", eta);
  if (!std::isfinite(alpha) || alpha < 0) throw InputError(fmt::format("sph.alpha = {} must not be negative", alpha));
  if (balsara && cullen_dehnen)
    throw InputError("sph.cullen_dehnen replaces the Balsara switch: set sph.balsara = false with it");
}

double Hydro::specific_energy(const Particles& p, std::size_t i) const {
  return p.entropy[i] * std::pow(p.sigma[i], params_.gamma - 1) / (params_.gamma - 1);
}

namespace {

// The median smoothing length, the cell size of the neighbour grid.
double median_h(const std::vector<double>& h) {
  std::vector<double> c(h);
  std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
  return c[c.size() / 2];
}

// body(i, neighbours) for every particle i, threads over particles: the cell list's neighbours within
// h_i (symmetric: also those whose h_j reaches i), in its fixed order.
template <class Body>
void for_each_with_neighbours(const CellList& cells, const Particles& p, bool symmetric, Body&& body) {
  const std::size_t n = p.size();
#pragma omp parallel
  {
    std::vector<std::size_t> nb;
#pragma omp for schedule(dynamic, 128)
    for (std::size_t i = 0; i < n; ++i) {
      nb.clear();
      cells.query(p.x[i], p.y[i], p.h[i], symmetric, nb);
      body(i, nb);
    }
  }
}

// A particle's candidate neighbours of one gather: indices, distances and masses, computed once.
struct Candidates {
  std::vector<std::size_t> nb;
  std::vector<double> dist, mass;
};

// The smoothing length of one particle, with sigma and dsigma/dh at it (the last iteration's).
struct SmoothingLength {
  double h = 0, sigma = 0, dsigma_dh = 0;
  int iterations = 0;
  bool converged = false;
};

// Newton on f(h) = sigma(h) - m eta^2 / h^2 over candidates within 1.1 h; gather again when h
// outgrows them (a step changes h by far less). f' = dsigma/dh + 2 m eta^2 / h^3 > 0 away from
// pathological configurations; steps are limited to a factor 1.3 either way. The candidates beyond h
// add exact zeros, so the sums, and h, do not depend on the reach.
SmoothingLength solve_smoothing_length(const CellList& cells, const Particles& p, std::size_t i, double target_m,
                                       Candidates& c) {
  const double xi = p.x[i], yi = p.y[i];
  SmoothingLength r;
  double h = p.h[i], s = 0, ds = 0;
  for (int gather = 0; gather < 40 && !r.converged; ++gather) {
    const double reach = 1.1 * h;
    c.nb.clear();
    cells.query(xi, yi, reach, false, c.nb);
    c.dist.resize(c.nb.size());
    c.mass.resize(c.nb.size());
    for (std::size_t k = 0; k < c.nb.size(); ++k) {
      const double dx = xi - p.x[c.nb[k]], dy = yi - p.y[c.nb[k]];
      c.dist[k] = std::sqrt(dx * dx + dy * dy);
      c.mass[k] = p.m[c.nb[k]];
    }
    for (int it = 0; it < 60; ++it) {
      ++r.iterations;
      s = 0;
      ds = 0;
      for (std::size_t k = 0; k < c.nb.size(); ++k) {
        s += c.mass[k] * WendlandC2::w(c.dist[k], h);
        ds += c.mass[k] * WendlandC2::dw_dh(c.dist[k], h);
      }
      const double t = target_m / (h * h);
      const double f = s - t, fp = ds + 2 * t / h;
      double hn = fp > 0 ? h - f / fp : (f > 0 ? h / 1.3 : h * 1.3);
      hn = std::clamp(hn, h / 1.3, h * 1.3);
      if (std::abs(hn - h) <= 1e-10 * h) {
        r.converged = true;
        break;
      }
      h = hn;
      if (h > reach) break;  // gather again with the larger h
    }
  }
  r.h = h;
  r.sigma = s;
  r.dsigma_dh = ds;
  return r;
}

// sum_j m_j v_ij . grad_i W_ij and sum_j m_j v_ij x grad_i W_ij over the candidates within h (div v
// and curl v times -sigma_i Omega_i).
std::pair<double, double> velocity_sums(const Particles& p, std::size_t i, double h, const Candidates& c) {
  double dv = 0, cv = 0;
  for (std::size_t k = 0; k < c.nb.size(); ++k) {
    const double r = c.dist[k];
    if (r >= h || r == 0) continue;
    const std::size_t j = c.nb[k];
    const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
    const double g = WendlandC2::dw_dr(r, h) / r;
    const double vx = p.vx[i] - p.vx[j], vy = p.vy[i] - p.vy[j];
    dv += c.mass[k] * g * (vx * dx + vy * dy);
    cv += c.mass[k] * g * (vx * dy - vy * dx);
  }
  return {dv, cv};
}

}  // namespace

int Hydro::density(Particles& p) {
  const std::size_t n = p.size();
  if (n == 0) return 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.h[i] > 0) || !std::isfinite(p.h[i]))
      throw SolveError(fmt::format("particle {} has smoothing length {}", p.id[i], p.h[i]));
  cells_.build(p.x, p.y, p.h, median_h(p.h));
  const double eta2 = params_.eta * params_.eta, gamma = params_.gamma;
  int worst = 0;
  std::size_t failed = n;  // the first particle whose h did not converge (reported after the threads)
#pragma omp parallel reduction(max : worst) reduction(min : failed)
  {
    Candidates c;
#pragma omp for schedule(dynamic, 128)
    for (std::size_t i = 0; i < n; ++i) {
      const SmoothingLength sl = solve_smoothing_length(cells_, p, i, p.m[i] * eta2, c);
      if (!sl.converged) failed = std::min(failed, i);
      worst = std::max(worst, sl.iterations);
      // The converged h is the last iteration's, so sigma and dsigma/dh are its own. Then div v and
      // curl v (sigma_i div v_i = -sum_j m_j v_ij . grad_i W_ij / Omega_i; curl likewise with the
      // cross product).
      const double h = sl.h, s = sl.sigma;
      const auto [dv, cv] = velocity_sums(p, i, h, c);
      p.h[i] = h;
      p.sigma[i] = s;
      p.omega[i] = 1 + h / (2 * s) * sl.dsigma_dh;
      p.divv[i] = -dv / (p.omega[i] * s);
      p.curlv[i] = -cv / (p.omega[i] * s);
      p.pressure[i] = p.entropy[i] * std::pow(s, gamma);
      p.sound[i] = std::sqrt(gamma * p.pressure[i] / s);
    }
  }
  if (failed < n)
    throw SolveError(fmt::format("SPH density: the smoothing length of particle {} at ({:.4g}, {:.4g}) did not converge",
                                 p.id[failed], p.x[failed], p.y[failed]));
  // Later queries (forces) must see the converged h.
  cells_.build(p.x, p.y, p.h, median_h(p.h));
  return worst;
}

void Hydro::viscosity_switch(Particles& p, double dt) {
  if (!params_.cullen_dehnen) return;
  if (!(dt > 0)) {
    std::fill(p.alpha.begin(), p.alpha.end(), 0.0);
    p.divv_old = p.divv;
    return;
  }
  constexpr double decay = 0.05;  // Cullen & Dehnen's l: alpha relaxes over about 10 h / v
  const double alpha_max = params_.alpha;
  for_each_with_neighbours(cells_, p, false, [&](std::size_t i, const std::vector<std::size_t>& nb) {
    const double hi = p.h[i];
    // R (-1: every neighbour compressing, +1: every one expanding) and the velocity gradient
    // T_ab = dv_a / dx_b = -sum_j m_j v_ij,a grad_b W_ij / (Omega_i sigma_i).
    double r_sum = 0, txx = 0, txy = 0, tyx = 0, tyy = 0;
    for (std::size_t j : nb) {
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], r = std::sqrt(dx * dx + dy * dy);
      if (r >= hi) continue;
      r_sum += (p.divv[j] < 0 ? -1.0 : 1.0) * p.m[j] * WendlandC2::w(r, hi);
      if (r > 0) {
        const double g = p.m[j] * WendlandC2::dw_dr(r, hi) / r;
        const double vx = p.vx[i] - p.vx[j], vy = p.vy[i] - p.vy[j];
        txx += g * vx * dx;
        txy += g * vx * dy;
        tyx += g * vy * dx;
        tyy += g * vy * dy;
      }
    }
    const double norm = -1 / (p.omega[i] * p.sigma[i]);
    const double sxx = 0.5 * norm * (txx - tyy), sxy = 0.5 * norm * (txy + tyx);
    const double shear2 = 2 * (sxx * sxx + sxy * sxy);  // S:S
    const double R = r_sum / p.sigma[i];
    const double q = 2 * std::pow(1 - R, 4) * p.divv[i], q2 = q * q;
    const double xi = q2 > 0 ? q2 / (q2 + shear2) : 0.0;
    const double a = xi * std::max(-(p.divv[i] - p.divv_old[i]) / dt, 0.0);
    const double v = 0.5 * p.vsig[i], h2a = hi * hi * a;
    const double alpha_loc = h2a > 0 ? alpha_max * h2a / (v * v + h2a) : 0.0;
    const double tau = hi / (2 * decay * v);
    const double decayed = alpha_loc + (p.alpha[i] - alpha_loc) * std::exp(-dt / tau);
    p.alpha[i] = p.alpha[i] < alpha_loc ? alpha_loc : decayed;
  });
  p.divv_old = p.divv;
}

void Hydro::gradient_matrices(const Particles& p) {
  const std::size_t n = p.size();
  cxx_.resize(n);
  cxy_.resize(n);
  cyy_.resize(n);
  for_each_with_neighbours(cells_, p, false, [&](std::size_t i, const std::vector<std::size_t>& nb) {
    const double hi = p.h[i];
    double txx = 0, txy = 0, tyy = 0;  // tau_i = sum_j V_j (r_j - r_i)(r_j - r_i)^T W(r_ij, h_i)
    for (std::size_t j : nb) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], r = std::sqrt(dx * dx + dy * dy);
      if (r >= hi) continue;
      const double vw = p.m[j] / p.sigma[j] * WendlandC2::w(r, hi);
      txx += vw * dx * dx;
      txy += vw * dx * dy;
      tyy += vw * dy * dy;
    }
    const double det = txx * tyy - txy * txy;
    const bool invertible = det > 1e-12 * (txx + tyy) * (txx + tyy);  // NaN marks it (no throw in threads)
    cxx_[i] = invertible ? tyy / det : std::nan("");
    cxy_[i] = -txy / det;
    cyy_[i] = txx / det;
  });
  for (std::size_t i = 0; i < n; ++i)
    if (std::isnan(cxx_[i]))
      throw SolveError(fmt::format("SPH integral gradients: the neighbours of particle {} lie on a line", p.id[i]));
}

namespace {

// What a force pass holds fixed: the viscosity's coefficient and switch, and the gradient form.
struct ForceTerms {
  double gamma, alpha;
  bool own;       // cullen_dehnen: each particle's alpha, not alpha times a switch
  bool balsara;
  bool integral;  // integral_gradients
  const std::vector<double>&cxx, &cxy, &cyy;  // C_i of the integral gradients
  // The coefficient of a pair is scale (f_i + f_j) / 2: alpha times Balsara's f, alpha, or the
  // particles' own alpha_i.
  double scale() const { return own ? 1.0 : alpha; }
  double factor(const Particles& p, std::size_t k) const {
    if (own) return p.alpha[k];
    if (!balsara) return 1.0;
    return std::abs(p.divv[k]) / (std::abs(p.divv[k]) + std::abs(p.curlv[k]) + 1e-4 * p.sound[k] / p.h[k]);
  }
};

// Particle i's sums over its neighbours; work: sum_j m_j v_ij . G_ij(h_i) (integral gradients only).
struct ForceSums {
  double ax = 0, ay = 0, heat = 0, work = 0, vsig_max = 0;
};

// The pair i, j of separation (dx, dy), r and relative velocity (vx, vy) with the integral gradients:
// G_ij(h_i) and -G_ji(h_j), C (r_j - r_i) W, in place of grad_i W(h_i) / Omega_i and
// grad_i W(h_j) / Omega_j. visc: Pi_ij.
inline void add_integral_pair(const Particles& p, const std::vector<double>& cxx, const std::vector<double>& cxy,
                              const std::vector<double>& cyy, std::size_t i, std::size_t j, double dx, double dy,
                              double r, double vx, double vy, double pi_term, double visc, ForceSums& s) {
  const double wi = WendlandC2::w(r, p.h[i]), wj = WendlandC2::w(r, p.h[j]);
  const double gix = -(cxx[i] * dx + cxy[i] * dy) * wi, giy = -(cxy[i] * dx + cyy[i] * dy) * wi;
  const double gjx = -(cxx[j] * dx + cxy[j] * dy) * wj, gjy = -(cxy[j] * dx + cyy[j] * dy) * wj;
  const double pj_term = p.pressure[j] / (p.sigma[j] * p.sigma[j]);
  const double gbx = 0.5 * (gix + gjx), gby = 0.5 * (giy + gjy);
  s.ax -= p.m[j] * (pi_term * gix + pj_term * gjx + visc * gbx);
  s.ay -= p.m[j] * (pi_term * giy + pj_term * gjy + visc * gby);
  s.heat += p.m[j] * visc * (vx * gbx + vy * gby);
  s.work += p.m[j] * (vx * gix + vy * giy);
}

// The same pair with the kernel gradients grad W(h_i) / Omega_i, grad W(h_j) / Omega_j; w: v_ij . r_ij / r.
inline void add_kernel_pair(const Particles& p, std::size_t i, std::size_t j, double dx, double dy, double r,
                            double w, double pi_term, double visc, bool viscous, ForceSums& s) {
  const double gi = WendlandC2::dw_dr(r, p.h[i]), gj = WendlandC2::dw_dr(r, p.h[j]);
  const double pj_term = p.pressure[j] / (p.omega[j] * p.sigma[j] * p.sigma[j]);
  double scalar = p.m[j] * (pi_term * gi + pj_term * gj);  // times r_ij / r: the acceleration is -scalar r_ij/r
  if (viscous) {
    const double gbar = 0.5 * (gi + gj);
    scalar += p.m[j] * visc * gbar;
    s.heat += p.m[j] * visc * gbar * w;
  }
  s.ax -= scalar * dx / r;
  s.ay -= scalar * dy / r;
}

// Pressure and viscous acceleration, dA/dt and the largest signal velocity of particle i from its
// neighbours nb.
void particle_forces(Particles& p, std::size_t i, const std::vector<std::size_t>& nb, const ForceTerms& t) {
  const double si = p.sigma[i], ci = p.sound[i], gamma = t.gamma, scale = t.scale();
  const double pi_term = p.pressure[i] / ((t.integral ? 1.0 : p.omega[i]) * si * si);
  const double fi = t.factor(p, i);
  ForceSums s;
  s.vsig_max = 2 * ci;
  for (std::size_t j : nb) {
    if (j == i) continue;
    const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], r = std::sqrt(dx * dx + dy * dy);
    if (r == 0) continue;
    const double vx = p.vx[i] - p.vx[j], vy = p.vy[i] - p.vy[j];
    const double w = (vx * dx + vy * dy) / r;
    const double vsig = ci + p.sound[j] - 3 * std::min(w, 0.0);
    s.vsig_max = std::max(s.vsig_max, vsig);
    const bool viscous = w < 0 && t.alpha > 0;
    // Pi_ij
    const double visc = viscous ? -scale * 0.5 * (fi + t.factor(p, j)) * vsig * w / (si + p.sigma[j]) : 0.0;
    if (t.integral)
      add_integral_pair(p, t.cxx, t.cxy, t.cyy, i, j, dx, dy, r, vx, vy, pi_term, visc, s);
    else
      add_kernel_pair(p, i, j, dx, dy, r, w, pi_term, visc, viscous, s);
  }
  p.ax[i] = s.ax;
  p.ay[i] = s.ay;
  p.dentropy[i] = (gamma - 1) / (2 * std::pow(si, gamma - 1)) * s.heat;
  // With integral gradients the pressure work on i, P_i / sigma_i^2 sum_j m_j v_ij . G_ij(h_i), is
  // not the P_i / sigma_i^2 dsigma_i/dt = -P_i div v_i / sigma_i that A's constancy implies: A takes
  // the difference, so that du_i/dt is the forces' work and the total energy is conserved.
  if (t.integral) p.dentropy[i] += (gamma - 1) / std::pow(si, gamma - 1) * pi_term * (s.work + si * p.divv[i]);
  p.vsig[i] = s.vsig_max;
}

}  // namespace

void Hydro::forces(Particles& p) {
  if (params_.integral_gradients) gradient_matrices(p);
  const ForceTerms t{params_.gamma, params_.viscosity ? params_.alpha : 0.0, params_.cullen_dehnen, params_.balsara,
                     params_.integral_gradients, cxx_, cxy_, cyy_};
  for_each_with_neighbours(cells_, p, true, [&](std::size_t i, const std::vector<std::size_t>& nb) {
    particle_forces(p, i, nb, t);
  });
}

}  // namespace diskgrav::sph
