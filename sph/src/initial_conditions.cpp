// Ring placement of equal-mass particles by inverting the cumulative mass M(r) of the disk profile.
#include "diskgrav/sph/initial_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "diskgrav/error.hpp"

namespace diskgrav::sph {

DiskModel DiskModel::from(const Scene& s) {
  DiskModel d;
  d.mass = s.disk.mass;
  d.radius = s.disk.radius;
  d.amplitude = s.rings.amplitude;
  d.width = s.rings.width;
  d.centres = s.rings.centres;
  d.temperature = s.disk.temperature;
  d.temperature_radius = s.disk.temperature_radius;
  d.temperature_exponent = s.disk.temperature_exponent;
  d.taper_radius = s.sph.accretion_radius;
  d.taper_width = s.disk.inner_taper;
  return d;
}

double DiskModel::sigma0() const { return 3 * mass / (2 * std::numbers::pi * radius * radius); }

double DiskModel::maclaurin(double r) const {
  const double q = 1 - r * r / (radius * radius);
  return q > 0 ? sigma0() * std::sqrt(q) : 0.0;
}

// A disk that reaches the accretion radius at full density faces the hole with a pressure edge. The
// taper takes sigma, and with T ~ sigma^q the pressure, to zero there with zero slope; it is 1 beyond
// r_a + w with a continuous slope (the ring bumps' cos^2 shape, mirrored). It lowers the hot disk's
// accreted mass but not its inner drain, which shrinks with particle number instead
// (results/sph/hot-disk/README.md, "What drains the inner disk").
double DiskModel::taper(double r) const {
  if (taper_width == 0 || r >= taper_radius + taper_width) return 1.0;
  if (r <= taper_radius) return 0.0;
  const double s = std::sin(std::numbers::pi * (r - taper_radius) / (2 * taper_width));
  return s * s;
}

double DiskModel::bump(double r) const {
  double b = 0;
  for (double c : centres)
    if (std::abs(r - c) < width / 2) {
      const double v = std::cos(std::numbers::pi * (r - c) / width);
      b += amplitude * v * v;
    }
  return b;
}

// T = T* (sigma / sigma(r_T))^q, sigma(r_T) the Maclaurin value (the taper would make it zero where
// r_T is the accretion radius). With q = 1 (the paper's) p* ~ sigma^2 and the pressure acceleration
// (1/sigma) dp*/dr ~ (1 - r/R)^((q - 2) / 2) diverges at the Maclaurin edge, so a hot disk's rim is
// pressure-dominated (clamped); from q = 2 it stays finite. q = 1 skips the pow() but is not bit for
// bit the code before the key, which computed T* sigma / sigma(r_T): the entropies differ in the last
// bit, and the runs of 1970e836 and 6681515 part from later ones by ~1e-6 in the ring amplitudes at t = 5.
double DiskModel::temperature_at(double r) const {
  const double x = unperturbed(r) / maclaurin(temperature_radius);
  return temperature * (temperature_exponent == 1 ? x : std::pow(x, temperature_exponent));
}

Wave Wave::from(const Scene& s) {
  return {s.wave.amplitude, s.wave.wavelength, s.wave.centre, s.wave.extent};
}

double Wave::displacement(double r) const {
  const double L = extent * wavelength, k = 2 * std::numbers::pi / wavelength;
  if (std::abs(r - centre) >= L) return 0.0;
  const double w = std::cos(std::numbers::pi * (r - centre) / (2 * L));
  return -(amplitude / k) * std::sin(k * (r - centre)) * w * w;
}

void set_circular_velocity(Particles& p, std::size_t i, double v_phi) {
  const double r = std::hypot(p.x[i], p.y[i]);
  p.vx[i] = -v_phi * p.y[i] / r;
  p.vy[i] = v_phi * p.x[i] / r;
}

RotationCurve::RotationCurve(const Particles& p) {
  std::vector<std::pair<double, double>> table;
  table.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) table.emplace_back(std::hypot(p.x[i], p.y[i]), std::hypot(p.vx[i], p.vy[i]));
  std::sort(table.begin(), table.end());
  for (std::size_t a = 0; a < table.size();) {  // one ring: the same radius to round-off
    std::size_t b = a;
    double sum = 0;
    while (b < table.size() && table[b].first - table[a].first < 1e-12 * table[a].first) sum += table[b++].second;
    r_.push_back(table[a].first);
    v_.push_back(sum / static_cast<double>(b - a));
    a = b;
  }
}

double RotationCurve::at(double r) const {
  const auto it = std::lower_bound(r_.begin(), r_.end(), r);
  if (it == r_.begin()) return v_.front();
  if (it == r_.end()) return v_.back();
  const std::size_t k = static_cast<std::size_t>(it - r_.begin());
  const double f = (r - r_[k - 1]) / (r_[k] - r_[k - 1]);
  return (1 - f) * v_[k - 1] + f * v_[k];
}

void RotationCurve::apply(Particles& p) const {
  for (std::size_t i = 0; i < p.size(); ++i) set_circular_velocity(p, i, at(std::hypot(p.x[i], p.y[i])));
}

void impose_wave(Particles& p, const Wave& wave) {
  const RotationCurve curve(p);  // the unperturbed equilibrium
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]), scale = 1 + wave.displacement(r) / r;
    p.x[i] *= scale;
    p.y[i] *= scale;
  }
  curve.apply(p);
}

namespace {

// Cumulative mass table M(r) = int 2 pi r sigma dr by the trapezoid rule on a fine grid of
// [r_inner, R], and its inverse, linear between table points.
class MassTable {
 public:
  MassTable(const DiskModel& disk, double r_inner) : R_(disk.radius), dr_((R_ - r_inner) / nt), rt_(nt + 1), mt_(nt + 1, 0.0) {
    for (std::size_t k = 0; k <= nt; ++k) rt_[k] = r_inner + k * dr_;
    for (std::size_t k = 1; k <= nt; ++k)
      mt_[k] = mt_[k - 1] + 0.5 * dr_ * 2 * std::numbers::pi * (rt_[k - 1] * disk.sigma(rt_[k - 1]) + rt_[k] * disk.sigma(rt_[k]));
  }
  double total() const { return mt_[nt]; }
  double radius_of(double mass) const {
    const auto it = std::lower_bound(mt_.begin(), mt_.end(), mass);
    if (it == mt_.begin()) return rt_[0];
    if (it == mt_.end()) return R_;
    const std::size_t k = static_cast<std::size_t>(it - mt_.begin());
    const double f = (mass - mt_[k - 1]) / (mt_[k] - mt_[k - 1]);
    return rt_[k - 1] + f * dr_;
  }

 private:
  static constexpr std::size_t nt = 200000;
  double R_, dr_;
  std::vector<double> rt_, mt_;
};

// Equal-mass particles at (xs, ys) carrying `total`, with h = eta sqrt(m / sigma) of the model.
Particles particles_at(const std::vector<double>& xs, const std::vector<double>& ys, double total, double eta,
                       const DiskModel& disk) {
  Particles p;
  const std::size_t np = xs.size();
  p.resize(np);
  const double mp = total / static_cast<double>(np);  // exact total mass on the particles
  for (std::size_t i = 0; i < np; ++i) {
    p.x[i] = xs[i];
    p.y[i] = ys[i];
    p.m[i] = mp;
    p.id[i] = static_cast<std::int64_t>(i);
    const double r = std::hypot(xs[i], ys[i]);
    p.h[i] = eta * std::sqrt(mp / std::max(disk.sigma(r), 0.05 * disk.sigma0()));
  }
  return p;
}

// The disk's mass inside r_inner (not placed: it would be accreted at once).
double mass_inside(const DiskModel& disk, double r_inner) {
  const int ni = 1000;
  double mass = 0;
  for (int k = 0; k < ni; ++k) {
    const double r = (k + 0.5) * r_inner / ni;
    mass += 2 * std::numbers::pi * r * disk.sigma(r) * r_inner / ni;
  }
  return mass;
}

}  // namespace

Particles place_disk(const DiskModel& disk, std::size_t count, double r_inner, double eta, unsigned long long seed,
                     PlacementReport& report) {
  if (count == 0) throw InputError("particles.count must be positive");
  const double R = disk.radius;
  const MassTable table(disk, r_inner);
  const double total = table.total();
  const double m = total / static_cast<double>(count);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  std::vector<double> xs, ys;
  double inner_mass = 0;  // M at the inner edge of the next ring's annulus
  report = {};
  while (total - inner_mass > 0.5 * m) {
    const double r_edge = table.radius_of(inner_mass);
    // Ring spacing: the local interparticle distance sqrt(m / sigma) at the ring's centre.
    double d = std::sqrt(m / std::max(disk.sigma(r_edge), 1e-300));
    for (int it = 0; it < 3; ++it) d = std::sqrt(m / std::max(disk.sigma(std::min(r_edge + d / 2, R)), 1e-300));
    const double rc = std::min(r_edge + d / 2, R);
    std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(2 * std::numbers::pi * rc / d)));
    // The annulus holds n m; the last ring takes what is left.
    const double left = total - inner_mass;
    if (n * m > left) n = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(left / m)));
    // Place the ring at its annulus's mass median.
    const double r_ring = table.radius_of(inner_mass + 0.5 * std::min(n * m, left));
    const double offset = phase(rng);
    for (std::size_t k = 0; k < n; ++k) {
      const double phi = 2 * std::numbers::pi * (k + offset) / n;
      xs.push_back(r_ring * std::cos(phi));
      ys.push_back(r_ring * std::sin(phi));
    }
    inner_mass += n * m;
    ++report.rings;
  }
  Particles p = particles_at(xs, ys, total, eta, disk);
  report.mass_placed = total;
  report.mass_not_placed += mass_inside(disk, r_inner);
  return p;
}

}  // namespace diskgrav::sph
