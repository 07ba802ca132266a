// Hydro alone (no gravity): Sod's shock tube in 2D against the exact Riemann solution (Toro 2009,
// ch. 4): an L1 bound on sigma at two particle numbers and its convergence when the spacing halves;
// the same bound with the Cullen-Dehnen switch, whose alpha must rise at the shock and stay off ahead.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/integrator.hpp"

using namespace diskgrav::sph;

namespace {

struct State {
  double rho, u, p;
};

// Exact solution of the Riemann problem at x/t = s (Toro's pressure function and Newton iteration).
class ExactRiemann {
 public:
  ExactRiemann(State l, State r, double gamma) : l_(l), r_(r), g_(gamma) {
    cl_ = std::sqrt(g_ * l.p / l.rho);
    cr_ = std::sqrt(g_ * r.p / r.rho);
    double p = 0.5 * (l.p + r.p);
    for (int it = 0; it < 100; ++it) {
      double fl, dl, fr, dr;
      f(p, l_, cl_, fl, dl);
      f(p, r_, cr_, fr, dr);
      const double pn = std::max(1e-12, p - (fl + fr + r.u - l.u) / (dl + dr));
      if (std::abs(pn - p) < 1e-14 * p) break;
      p = pn;
    }
    ps_ = p;
    double fl, dl, fr, dr;
    f(p, l_, cl_, fl, dl);
    f(p, r_, cr_, fr, dr);
    us_ = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);
  }
  double density(double s) const {
    const double gm = (g_ - 1) / (g_ + 1);
    if (s < us_) {  // left of the contact: rarefaction (Sod's left wave)
      const double rho_star = l_.rho * std::pow(ps_ / l_.p, 1 / g_);
      const double c_star = cl_ * std::pow(ps_ / l_.p, (g_ - 1) / (2 * g_));
      if (s < l_.u - cl_) return l_.rho;
      if (s > us_ - c_star) return rho_star;
      return l_.rho * std::pow(2 / (g_ + 1) + gm / cl_ * (l_.u - s), 2 / (g_ - 1));
    }
    // Right of the contact: shock.
    const double rho_star = r_.rho * (ps_ / r_.p + gm) / (gm * ps_ / r_.p + 1);
    return s < shock_speed() ? rho_star : r_.rho;
  }
  double shock_speed() const {
    return r_.u + cr_ * std::sqrt((g_ + 1) / (2 * g_) * ps_ / r_.p + (g_ - 1) / (2 * g_));
  }

 private:
  void f(double p, const State& k, double c, double& fv, double& df) const {
    if (p > k.p) {  // shock
      const double a = 2 / ((g_ + 1) * k.rho), b = (g_ - 1) / (g_ + 1) * k.p, q = std::sqrt(a / (p + b));
      fv = (p - k.p) * q;
      df = q * (1 - 0.5 * (p - k.p) / (b + p));
    } else {  // rarefaction
      fv = 2 * c / (g_ - 1) * (std::pow(p / k.p, (g_ - 1) / (2 * g_)) - 1);
      df = 1 / (k.rho * c) * std::pow(p / k.p, -(g_ + 1) / (2 * g_));
    }
  }
  State l_, r_;
  double g_, cl_ = 0, cr_ = 0, ps_ = 0, us_ = 0;
};

// Square lattices of equal-mass particles: spacing a for rho = 1 on x < 0, a sqrt(8) for rho = 1/8 on
// x > 0, over [-1, 1] x [-0.5, 0.5]; run to t = 0.15; L1 of sigma against the exact density over the
// particles with |y| < 0.2 and |x| < 0.45, which no wave from the free edges reaches by then.
struct SodResult {
  double l1;
  // Cullen-Dehnen, over |y| < 0.1: the largest alpha within 0.05 of the shock, in the rarefaction fan
  // (-0.3 < x < -0.1) and in the still gas left of it (-0.6 < x < -0.4: the fan's head is at -0.18,
  // smeared by a few support radii of 0.06; the free edge's rarefaction has come in to -0.7).
  double alpha_shock = 0, alpha_fan = 0, alpha_still = 0;
};

SodResult sod(double a, bool cullen_dehnen = false, bool integral_gradients = false) {
  const double gamma = 1.4, t_end = 0.15, m = a * a;
  const State left{1, 0, 1}, right{0.125, 0, 0.1};
  Particles p;
  std::vector<double> xs, ys, as;
  for (double spacing : {a, a * std::sqrt(8.0)}) {
    const bool is_left = spacing == a;
    const int nx = static_cast<int>(std::lround(1 / spacing)), ny = nx;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * 1.0 / nx;
        xs.push_back(is_left ? -x : x);
        ys.push_back(-0.5 + (j + 0.5) * 1.0 / ny);
        const State& s = is_left ? left : right;
        as.push_back(s.p / std::pow(s.rho, gamma));
      }
  }
  p.resize(xs.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = xs[i];
    p.y[i] = ys[i];
    p.m[i] = m;
    p.entropy[i] = as[i];
    p.h[i] = 3 * a;
    p.id[i] = static_cast<std::int64_t>(i);
  }
  HydroParams hp;
  hp.gamma = gamma;
  hp.balsara = false;  // a planar shock has no shear to protect
  hp.cullen_dehnen = cullen_dehnen;
  hp.integral_gradients = integral_gradients;
  Hydro hydro(hp);
  double step = 0;  // the step the switch sees (0 at the start)
  auto forces = [&] {
    hydro.density(p);
    hydro.viscosity_switch(p, step);
    hydro.forces(p);
  };
  forces();
  StepCriteria c;
  c.dt_max = 1;
  Leapfrog leapfrog;
  double t = 0;
  while (t < t_end - 1e-12) {
    const double dt = std::min(next_time_step(p, c), t_end - t);
    step = dt;
    leapfrog.step(p, dt, [] {}, forces);
    t += dt;
  }
  const ExactRiemann exact(left, right, gamma);
  SodResult out{0};
  const double shock = exact.shock_speed() * t_end;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.y[i]) >= 0.2) continue;
    if (std::abs(p.x[i]) < 0.45) {
      out.l1 += std::abs(p.sigma[i] - exact.density(p.x[i] / t_end));
      ++n;
    }
    if (std::abs(p.y[i]) >= 0.1) continue;  // the free edges' waves reach |y| = 0.2 at some x
    const double x = p.x[i], a_i = p.alpha[i];
    if (std::abs(x - shock) < 0.05) out.alpha_shock = std::max(out.alpha_shock, a_i);
    if (x > -0.3 && x < -0.1) out.alpha_fan = std::max(out.alpha_fan, a_i);
    if (x > -0.6 && x < -0.4) out.alpha_still = std::max(out.alpha_still, a_i);
  }
  out.l1 /= n;
  return out;
}

}  // namespace

TEST(SodShockTube, ExactRiemannSolverMatchesToro) {
  // Toro (2009) table 4.2, test 1: p* = 0.30313, u* = 0.92745; rho*L = 0.42632, rho*R = 0.26557.
  const ExactRiemann e({1, 0, 1}, {0.125, 0, 0.1}, 1.4);
  EXPECT_NEAR(e.density(0.5), 0.42632, 1e-4);
  EXPECT_NEAR(e.density(1.2), 0.26557, 1e-4);
  EXPECT_EQ(e.density(-2), 1.0);
  EXPECT_EQ(e.density(2), 0.125);
}

TEST(SodShockTube, L1ErrorBoundedAndConverging) {
  const double coarse = sod(0.02).l1, fine = sod(0.01).l1;
  std::printf("Sod L1(sigma): a = 0.02: %.4f, a = 0.01: %.4f, ratio %.2f\n", coarse, fine, coarse / fine);
  EXPECT_LT(coarse, 0.05);
  EXPECT_LT(fine, 0.03);
  // Discontinuities limit SPH to first order or a little below; demand at least order 0.5.
  EXPECT_GT(coarse / fine, std::pow(2.0, 0.5));
}

TEST(SodShockTube, CullenDehnenSwitchRisesAtTheShockAndStaysLowElsewhere) {
  const SodResult r = sod(0.02, true);
  std::printf("Sod with Cullen-Dehnen, a = 0.02: L1(sigma) %.4f; largest alpha at the shock %.3f, in the "
              "rarefaction %.3f, in the still gas %.2g\n", r.l1, r.alpha_shock, r.alpha_fan, r.alpha_still);
  EXPECT_LT(r.l1, 0.05);           // the fixed-alpha bound
  EXPECT_GT(r.alpha_shock, 0.3);   // alpha_max = 1: the shock switches it on
  EXPECT_LT(r.alpha_fan, 0.1);     // an expansion is no shock (fixed alpha: 1 there)
  EXPECT_LT(r.alpha_still, 1e-3);  // nothing moves: off
}

TEST(SodShockTube, IntegralGradientsBoundedAndConverging) {
  const double coarse = sod(0.02, false, true).l1, fine = sod(0.01, false, true).l1;
  std::printf("Sod with integral gradients, L1(sigma): a = 0.02: %.4f, a = 0.01: %.4f, ratio %.2f\n", coarse,
              fine, coarse / fine);
  EXPECT_LT(coarse, 0.05);
  EXPECT_LT(fine, 0.03);
  EXPECT_GT(coarse / fine, std::pow(2.0, 0.5));
}
