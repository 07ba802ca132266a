// The radial profiles of the analytic disks with their closed-form enclosed masses and potentials
// (docs/analytic-disks.md): Maclaurin family, uniform, Gaussian, exponential, Kuzmin, ring bump.
#include "radial_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "special_functions.hpp"

namespace diskgrav::analytic {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Maclaurin (Kalnajs) disk sigma = sigma0 sqrt(1 - R^2/a^2) and its smoother sibling
// sigma = sigma0 (1 - R^2/a^2)^(3/2): sigma0 (1 - x)^(k/2), x = R^2/a^2, k = 1 or 3.
class MaclaurinFamily : public Profile {
 public:
  MaclaurinFamily(double sigma0, double a, int k) : s0_(sigma0), a_(a), a2_(a * a), k_(k) {
    support = a;
    smooth = false;
    set_singular({a2_});
  }
  double sigma(double r2) const override {
    const double y = 1 - r2 / a2_;
    if (y <= 0) return 0;
    return k_ == 1 ? s0_ * std::sqrt(y) : s0_ * y * std::sqrt(y);
  }
  // S = sigma0 a^2/(k+2) (1 - b^(k+2)), b = sqrt(1-x); 1 - b^m = x/(1+b) sum_{i<m} b^i (m = k+2).
  double inner(double r2) const override {
    const double x = r2 / a2_;
    if (x >= 1) return total();
    const double b = std::sqrt(1 - x);
    double poly = 0, bi = 1;
    for (int i = 0; i < k_ + 2; ++i, bi *= b) poly += bi;
    return s0_ * a2_ / (k_ + 2) * x * poly / (1 + b);
  }
  // T = sigma0 a^2/(k+2) (1 - x)^((k+2)/2).
  double outer(double r2) const override {
    const double y = 1 - r2 / a2_;
    if (y <= 0) return 0;
    const double p = k_ == 1 ? y * std::sqrt(y) : y * y * std::sqrt(y);
    return s0_ * a2_ / (k_ + 2) * p;
  }
  double total() const override { return s0_ * a2_ / (k_ + 2); }
  double phi(double r) const override { return k_ == 1 ? phi1(r) : phi3(r); }
  double dphi_dr(double r) const override { return k_ == 1 ? dphi1(r) : dphi3(r); }
  std::string describe() const override {
    return std::string(k_ == 1 ? "maclaurin" : "maclaurin32") + " a=" + num(a_) + " sigma0=" + num(s0_) +
           (k_ == 1 ? " (sqrt edge at R=a)" : " ((1-R^2/a^2)^(3/2) edge at R=a)");
  }

 private:
  // k = 1. Inside: Phi = -(pi^2 sigma0 / (4a)) (2a^2 - R^2). Outside, with t = a/R:
  // Phi = -(sigma0 pi / (2a)) [(2a^2 - R^2) asin t + a sqrt(R^2 - a^2)] = -(sigma0 pi a / 2) f(t)/t^2,
  // f(t) = (2t^2 - 1) asin t + t sqrt(1 - t^2) = 4 int_0^t u asin u du
  //      = 4 sum d_n t^(2n+3) / ((2n+1)(2n+3))  (f ~ 4t^3/3: Phi -> -M/R).
  double phi1(double r) const {
    if (r <= a_) return -(kPi * kPi * s0_ * a_ / 4) * (2 - r * r / a2_);
    const double t = a_ / r;
    const double f = t < 0.5 ? 4 * dn_series(t, 3, [](int n) { return 1.0 / ((2 * n + 1) * (2 * n + 3)); })
                             : (2 * t * t - 1) * std::asin(t) + t * std::sqrt((1 - t) * (1 + t));
    return -(s0_ * kPi * a_ / 2) * f / (t * t);
  }
  // dPhi/dR = pi^2 sigma0 R / (2a) inside; (sigma0 pi / t) h(t) outside,
  // h(t) = asin t - t sqrt(1 - t^2) = 2 sum d_n t^(2n+3) / (2n+3).
  double dphi1(double r) const {
    if (r <= a_) return kPi * kPi * s0_ * r / (2 * a_);
    const double t = a_ / r;
    const double h = t < 0.5 ? 2 * dn_series(t, 3, [](int n) { return 1.0 / (2 * n + 3); })
                             : std::asin(t) - t * std::sqrt((1 - t) * (1 + t));
    return s0_ * kPi * h / t;
  }
  // k = 3: a superposition of k = 1 disks of radius s with weight 3 s ds / a^3. Inside:
  // Phi = -(3 pi^2 sigma0 a / 8) (1 - x + 3 x^2 / 8). Outside: Phi = -(3 pi sigma0 a / 2) F(t)/t^4,
  // F(t) = int_0^t u f(u) du = asin t (t^4/2 - t^2/2 + 3/16) + t sqrt(1-t^2) (3t^2/8 - 3/16)
  //      = 4 sum d_n t^(2n+5) / ((2n+1)(2n+3)(2n+5))   (F ~ 4t^5/15: Phi -> -M/R).
  double phi3(double r) const {
    const double x = r * r / a2_;
    if (r <= a_) return -(3 * kPi * kPi * s0_ * a_ / 8) * (1 - x + 0.375 * x * x);
    const double t = a_ / r, t2 = t * t;
    const double F =
        t < 0.5 ? 4 * dn_series(t, 5, [](int n) { return 1.0 / ((2 * n + 1) * (2 * n + 3) * (2 * n + 5)); })
                : std::asin(t) * (0.5 * t2 * t2 - 0.5 * t2 + 0.1875) +
                      t * std::sqrt((1 - t) * (1 + t)) * (0.375 * t2 - 0.1875);
    return -(3 * kPi * s0_ * a_ / 2) * F / (t2 * t2);
  }
  // dPhi/dR = (3 pi^2 sigma0 / 8) (2 R/a - 1.5 R^3/a^3) inside; (3 pi sigma0 / 2) G(t)/t^3 outside,
  // G(t) = t^2 f - 4F = asin t (t^2 - 3/4) + t sqrt(1-t^2) (3/4 - t^2/2) = 4 sum d_n t^(2n+5)/((2n+3)(2n+5)).
  double dphi3(double r) const {
    const double u = r / a_;
    if (r <= a_) return (3 * kPi * kPi * s0_ / 8) * (2 * u - 1.5 * u * u * u);
    const double t = a_ / r, t2 = t * t;
    const double G = t < 0.5 ? 4 * dn_series(t, 5, [](int n) { return 1.0 / ((2 * n + 3) * (2 * n + 5)); })
                             : std::asin(t) * (t2 - 0.75) + t * std::sqrt((1 - t) * (1 + t)) * (0.75 - 0.5 * t2);
    return (3 * kPi * s0_ / 2) * G / (t2 * t);
  }

  double s0_, a_, a2_;
  int k_;
};

// Uniform disk sigma = sigma0 for R < a. Inside, k = R/a: Phi = -4 sigma0 a E(k),
// dPhi/dR = 4 sigma0 (K(k) - E(k)) / k. Outside, k = a/R: Phi = -4 sigma0 R [E(k) - (1 - k^2) K(k)],
// dPhi/dR = 4 sigma0 (K(k) - E(k)). g is log-singular at the rim (Phi is finite there: -4 sigma0 a).
class Uniform final : public Profile {
 public:
  Uniform(double sigma0, double a) : s0_(sigma0), a_(a), a2_(a * a) {
    support = a;
    smooth = false;
    set_singular({a2_});
  }
  double sigma(double r2) const override { return r2 < a2_ ? s0_ : 0; }
  double inner(double r2) const override { return 0.5 * s0_ * std::min(r2, a2_); }
  double outer(double r2) const override { return r2 < a2_ ? 0.5 * s0_ * (a2_ - r2) : 0; }
  double total() const override { return 0.5 * s0_ * a2_; }
  double phi(double r) const override {
    if (r == a_) return -4 * s0_ * a_;  // E(1) = 1
    if (r < a_) {
      const Elliptic e = elliptic_k_kme(r / a_);
      return -4 * s0_ * a_ * (e.K - e.K_minus_E);
    }
    const double k = a_ / r;
    const Elliptic e = elliptic_k_kme(k);
    return -4 * s0_ * r * (k * k * e.K - e.K_minus_E);  // E - (1-k^2) K = k^2 K - (K - E)
  }
  double dphi_dr(double r) const override {
    if (r == a_) return kInf;
    if (r < a_) {
      if (r == 0) return 0;
      const double k = r / a_;
      return 4 * s0_ * elliptic_k_kme(k).K_minus_E / k;
    }
    return 4 * s0_ * elliptic_k_kme(a_ / r).K_minus_E;
  }
  std::string describe() const override { return "uniform a=" + num(a_) + " sigma0=" + num(s0_) + " (step at R=a)"; }

 private:
  double s0_, a_, a2_;
};

// Gaussian sigma = sigma0 exp(-R^2/(2 s^2)): Phi = -pi^(3/2) sqrt(2) s sigma0 e^-y I0(y),
// y = R^2/(4 s^2); dPhi/dR = pi^(3/2) sigma0 R / (sqrt(2) s) e^-y (I0(y) - I1(y)).
class Gaussian final : public Profile {
 public:
  Gaussian(double sigma0, double s)
      : s0_(sigma0), s_(s), phi0_(std::pow(kPi, 1.5) * std::sqrt(2.0) * s * sigma0),
        g0_(std::pow(kPi, 1.5) * sigma0 / (std::sqrt(2.0) * s)) {
    scale = s;
  }
  double sigma(double r2) const override { return s0_ * std::exp(-r2 / (2 * s_ * s_)); }
  double inner(double r2) const override { return -s0_ * s_ * s_ * std::expm1(-r2 / (2 * s_ * s_)); }
  double outer(double r2) const override { return s0_ * s_ * s_ * std::exp(-r2 / (2 * s_ * s_)); }
  double total() const override { return s0_ * s_ * s_; }
  // exp(-(x^2 + y^2)/(2 s^2)) = exp(-x^2/(2 s^2)) exp(-y^2/(2 s^2)): 2n exponentials, not n^2.
  double tensor_sum(const double* dx, const double* dy, const double* w, int n) const override {
    double sx = 0, sy = 0;
    for (int i = 0; i < n; ++i) {
      sx += w[i] * std::exp(-dx[i] * dx[i] / (2 * s_ * s_));
      sy += w[i] * std::exp(-dy[i] * dy[i] / (2 * s_ * s_));
    }
    return s0_ * sx * sy;
  }
  double phi(double r) const override { return -phi0_ * scaled_bessel_i(r * r / (4 * s_ * s_)).i0; }
  double dphi_dr(double r) const override { return g0_ * r * scaled_bessel_i(r * r / (4 * s_ * s_)).i0_minus_i1; }
  std::string describe() const override { return "gaussian s=" + num(s_) + " sigma0=" + num(s0_) + " (smooth)"; }

 private:
  double s0_, s_, phi0_, g0_;
};

// Exponential (Freeman) disk sigma = sigma0 exp(-R/Rd), y = R/(2 Rd):
// Phi = -pi sigma0 R [I0 K1 - I1 K0](y) = -2 pi sigma0 Rd A(y), dPhi/dR = 2 pi sigma0 y [I0 K0 - I1 K1]
// = 2 pi sigma0 B(y). For y > 20 the in-plane multipole series
// Phi = -(2 pi sigma0 Rd^2 / R) sum_n P_2n(0)^2 (2n+1)! (Rd/R)^(2n) (moments int sigma R^(2n+1) dR)
// is used instead: the Bessel products cancel to ~1/y^2 there, while the series' error is the
// mass beyond R, ~e^-2y. Cusp at the centre.
class Exponential final : public Profile {
 public:
  Exponential(double sigma0, double rd) : s0_(sigma0), rd_(rd) {
    scale = rd;
    smooth = false;
    set_singular({0.0});
  }
  double sigma(double r2) const override { return s0_ * std::exp(-std::sqrt(r2) / rd_); }
  // S = sigma0 Rd^2 (1 - (1 + u) e^-u), u = R/Rd; series sum_{k>=2} (-1)^k (k-1) u^k / k! for u < 1.
  double inner(double r2) const override {
    const double u = std::sqrt(r2) / rd_;
    if (u >= 1) return s0_ * rd_ * rd_ * (1 - (1 + u) * std::exp(-u));
    double term = u * u / 2, sum = 0;
    for (int k = 2; k < 40 && std::abs(term) > 1e-18 * std::abs(sum); ++k) {
      sum += term * (k - 1);
      term *= -u / (k + 1);
    }
    return s0_ * rd_ * rd_ * sum;
  }
  double outer(double r2) const override {
    const double u = std::sqrt(r2) / rd_;
    return s0_ * rd_ * rd_ * (1 + u) * std::exp(-u);
  }
  double total() const override { return s0_ * rd_ * rd_; }
  double phi(double r) const override {
    const double y = r / (2 * rd_);
    if (y > 20) return -(2 * kPi * s0_ * rd_ * rd_ / r) * multipole(rd_ / r, false);
    return -2 * kPi * s0_ * rd_ * exponential_disk_bessel(y).A;
  }
  double dphi_dr(double r) const override {
    const double y = r / (2 * rd_);
    if (y > 20) return (2 * kPi * s0_ * rd_ * rd_ / (r * r)) * multipole(rd_ / r, true);
    return 2 * kPi * s0_ * exponential_disk_bessel(y).B;
  }
  std::string describe() const override {
    return "exponential Rd=" + num(rd_) + " sigma0=" + num(s0_) + " (cusp at R=0)";
  }

 private:
  // sum_n P_2n(0)^2 (2n+1)! x^(2n) (times (2n+1) for the derivative); asymptotic, summed until the
  // terms stop decreasing or drop below rounding.
  static double multipole(double x, bool derivative) {
    double term = 1, sum = 1;  // n = 0
    for (int n = 1; n < 60; ++n) {
      const double next = term * (2.0 * n - 1) * (2.0 * n - 1) * (2.0 * n + 1) / (2.0 * n) * x * x;
      if (next > term) break;
      term = next;
      sum += derivative ? term * (2 * n + 1) : term;
      if (term < 1e-18 * sum) break;
    }
    return sum;
  }
  double s0_, rd_;
};

// Kuzmin disk sigma = a M / (2 pi (R^2 + a^2)^(3/2)): the field of a point mass M at z = -a seen
// from z > 0, so Phi(R, z) = -M / sqrt(R^2 + (a + |z|)^2) exactly. Smooth; poles at R^2 = -a^2.
class Kuzmin final : public Profile {
 public:
  Kuzmin(double mass, double a) : m_(mass), a_(a) { set_singular({-a * a}); }
  double sigma(double r2) const override {
    const double q2 = r2 + a_ * a_;
    return a_ * m_ / (2 * kPi * q2 * std::sqrt(q2));
  }
  // S = (M / 2 pi) (1 - a/q) = (M / 2 pi) R^2 / (q (q + a)), T = (M / 2 pi) a / q, q = sqrt(R^2 + a^2).
  double inner(double r2) const override {
    const double q = std::sqrt(r2 + a_ * a_);
    return m_ / (2 * kPi) * r2 / (q * (q + a_));
  }
  double outer(double r2) const override { return m_ / (2 * kPi) * a_ / std::sqrt(r2 + a_ * a_); }
  double total() const override { return m_ / (2 * kPi); }
  double phi(double r) const override { return -m_ / std::sqrt(r * r + a_ * a_); }
  double dphi_dr(double r) const override {
    const double q2 = r * r + a_ * a_;
    return m_ * r / (q2 * std::sqrt(q2));
  }
  bool has_phi3d() const override { return true; }
  double phi3d(double r, double z) const override {
    const double h = a_ + std::abs(z);
    return -m_ / std::sqrt(r * r + h * h);
  }
  std::string describe() const override { return "kuzmin a=" + num(a_) + " M=" + num(m_) + " (smooth)"; }

 private:
  double m_, a_;
};

// Ring bump delta sigma = A cos^2(pi (R - Rc) / w) for |R - Rc| < w/2 (the paper disk's rings):
// C^1, with second-derivative jumps at R = Rc -+ w/2. Density only. With d = R - R0 (R0 = Rc - w/2),
// sigma = A sin^2(pi d / w), and the enclosed mass is S = A (R0 J0(d) + J1(d)), the outer mass
// T = A (R1 J0(d') - J1(d')), d' = R1 - R, where
// J0(d) = int_0^d sin^2(pi t/w) dt = (k d - sin k d) / (2k), k = 2 pi / w,
// J1(d) = int_0^d t sin^2(pi t/w) dt = d (k d - sin k d) / (2k) - (x - sin x)(x + sin x) / k^2, x = k d/2
// (forms without cancellation near the edges).
class RingBump final : public Profile {
 public:
  RingBump(double amp, double rc, double width)
      : amp_(amp), rc_(rc), w_(width), r0_(rc - width / 2), r1_(rc + width / 2), k_(2 * kPi / width) {
    support = r1_;
    hole = r0_;
    smooth = false;
    set_singular({r0_ * r0_, r1_ * r1_, 0.0});  // 0: S and T are functions of R, not R^2
  }
  double sigma(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_ || r >= r1_) return 0;
    const double c = std::cos(kPi * (r - rc_) / w_);
    return amp_ * c * c;
  }
  double inner(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_) return 0;
    if (r >= r1_) return total();
    const double d = r - r0_;
    return amp_ * (r0_ * j0(d) + j1(d));
  }
  double outer(double r2) const override {
    const double r = std::sqrt(r2);
    if (r <= r0_) return total();
    if (r >= r1_) return 0;
    const double d = r1_ - r;
    return amp_ * (r1_ * j0(d) - j1(d));
  }
  double total() const override { return amp_ * w_ * rc_ / 2; }
  bool has_potential() const override { return false; }
  double phi(double) const override { throw std::logic_error("ring bump has no potential"); }
  double dphi_dr(double) const override { throw std::logic_error("ring bump has no potential"); }
  std::string describe() const override {
    return "ring bump " + num(amp_) + " cos^2 at r=" + num(rc_) + " width " + num(w_);
  }

 private:
  double j0(double d) const { return x_minus_sin(k_ * d) / (2 * k_); }
  double j1(double d) const {
    const double x = 0.5 * k_ * d;
    return d * x_minus_sin(k_ * d) / (2 * k_) - x_minus_sin(x) * (x + std::sin(x)) / (k_ * k_);
  }
  double amp_, rc_, w_, r0_, r1_, k_;
};

}  // namespace

std::unique_ptr<Profile> make_maclaurin(double sigma0, double a, int k) {
  return std::make_unique<MaclaurinFamily>(sigma0, a, k);
}
std::unique_ptr<Profile> make_uniform(double sigma0, double a) { return std::make_unique<Uniform>(sigma0, a); }
std::unique_ptr<Profile> make_gaussian(double sigma0, double s) { return std::make_unique<Gaussian>(sigma0, s); }
std::unique_ptr<Profile> make_exponential(double sigma0, double rd) {
  return std::make_unique<Exponential>(sigma0, rd);
}
std::unique_ptr<Profile> make_kuzmin(double mass, double a) { return std::make_unique<Kuzmin>(mass, a); }
std::unique_ptr<Profile> make_ring_bump(double amp, double rc, double width) {
  return std::make_unique<RingBump>(amp, rc, width);
}

}  // namespace diskgrav::analytic
