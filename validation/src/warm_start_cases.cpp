// The warm-start cases: a Gaussian clump as an analytic disk, the `clumps` disk turned and with clumps
// added, and the before/after densities of each case.
#include "warm_start_cases.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace study {

std::vector<std::string> case_names() { return {"rotate-cell", "rotate-0.01", "grow-clump", "new-clumps"}; }

namespace {

constexpr double pi = std::numbers::pi;

struct Clump {
  double x, y, s, sigma0;
};

// The clump that grows by 10 % (grow-clump) and the six that appear (new-clumps): inside the rim of
// `clumps` (r <= 0.8), widths 0.03 - 0.06 (1 - 2 cells of hr = 1/32), amplitudes like its own clumps.
constexpr Clump growing_clump{-0.55, -0.30, 0.05, 3.0};
constexpr double growth = 1.10;
constexpr Clump new_clumps[] = {{0.70, 0.10, 0.04, 3.0},   {-0.60, 0.05, 0.05, 2.5}, {0.00, 0.80, 0.03, 4.0},
                                {-0.35, -0.65, 0.05, 2.0}, {0.25, 0.55, 0.04, 3.0},  {0.55, -0.40, 0.06, 2.0}};

// Distance from the point (x, y) to the annular sector ra <= r <= rb, pa <= phi <= pb (pb - pa <= pi):
// inside the sector's angles the nearest point has the point's own angle; outside them it lies on one
// of the two radial edges.
double distance_to_sector(double x, double y, double ra, double rb, double pa, double pb) {
  const double r = std::hypot(x, y);
  double a = std::atan2(y, x) - pa;
  a -= 2 * pi * std::floor(a / (2 * pi));
  if (a <= pb - pa) return std::max({0.0, ra - r, r - rb});
  double d = INFINITY;
  for (double p : {pa, pb}) {
    const double ex = std::cos(p), ey = std::sin(p);
    const double t = std::clamp(x * ex + y * ey, ra, rb);
    d = std::min(d, std::hypot(x - t * ex, y - t * ey));
  }
  return d;
}

// A Gaussian clump sigma0 exp(-d^2 / (2 s^2)) about (x, y): the named `gaussian` disk moved and
// rescaled. Its Phi is sigma0 s f(d / s), so Phi_c(p) = (sigma0 / sigma_g)(s / s_g) Phi_g((p - c) s_g / s)
// and g_c(p) = (sigma0 / sigma_g) g_g((p - c) s_g / s), with sigma_g = sigma(0) and s_g from the mass
// 2 pi s_g^2 sigma_g of the named disk. Cell and sector averages: the base class's adaptive cubature,
// skipped beyond 10 s (exp(-50) ~ 2e-22 of the peak).
class GaussianClump final : public AnalyticDisk {
 public:
  GaussianClump(const AnalyticDisk& unit, Clump c)
      : unit_(unit), c_(c), sigma_u_(unit.sigma(0, 0)), s_u_(std::sqrt(unit.mass() / (2 * pi * sigma_u_))) {}

  std::string name() const override { return "clump"; }
  double sigma(double x, double y) const override {
    const double dx = x - c_.x, dy = y - c_.y;
    return c_.sigma0 * std::exp(-(dx * dx + dy * dy) / (2 * c_.s * c_.s));
  }
  double phi(double x, double y) const override {
    const double k = s_u_ / c_.s;
    return c_.sigma0 / sigma_u_ / k * unit_.phi((x - c_.x) * k, (y - c_.y) * k);
  }
  Vec2 accel(double x, double y) const override {
    const double k = s_u_ / c_.s, a = c_.sigma0 / sigma_u_;
    const Vec2 g = unit_.accel((x - c_.x) * k, (y - c_.y) * k);
    return {a * g.x, a * g.y};
  }
  double mass() const override { return 2 * pi * c_.s * c_.s * c_.sigma0; }
  double support_radius() const override { return INFINITY; }
  double extent() const override { return unit_.extent(); }
  double mass_outside_extent() const override { return 0; }
  bool smooth() const override { return true; }
  std::string description() const override {
    return fmt::format("gaussian clump (x,y,s,sigma0) = ({},{},{},{})", c_.x, c_.y, c_.s, c_.sigma0);
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    const double dx = std::max({0.0, xa - c_.x, c_.x - xb}), dy = std::max({0.0, ya - c_.y, c_.y - yb});
    return std::hypot(dx, dy) > 10 * c_.s ? 0.0 : AnalyticDisk::cell_average(xa, xb, ya, yb);
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    return distance_to_sector(c_.x, c_.y, ra, rb, pa, pb) > 10 * c_.s ? 0.0
                                                                      : AnalyticDisk::sector_average(ra, rb, pa, pb);
  }

 private:
  const AnalyticDisk& unit_;
  Clump c_;
  double sigma_u_, s_u_;
};

// A base disk turned by `rotation` (counter-clockwise; analytic_disk.hpp's rotated_disk) plus clumps:
// what the density becomes between two solves.
class ChangedDisk final : public AnalyticDisk {
 public:
  ChangedDisk(std::string name, const AnalyticDisk& base, double rotation, const AnalyticDisk& unit,
              std::span<const Clump> clumps)
      : name_(std::move(name)), turned_(rotated_disk(base, rotation)), rot_(rotation) {
    for (const Clump& c : clumps) clumps_.push_back(std::make_unique<GaussianClump>(unit, c));
  }

  std::string name() const override { return name_; }
  double sigma(double x, double y) const override {
    double v = turned_->sigma(x, y);
    for (const auto& c : clumps_) v += c->sigma(x, y);
    return v;
  }
  double phi(double x, double y) const override {
    double v = turned_->phi(x, y);
    for (const auto& c : clumps_) v += c->phi(x, y);
    return v;
  }
  Vec2 accel(double x, double y) const override {
    Vec2 g = turned_->accel(x, y);
    for (const auto& c : clumps_) {
      const Vec2 k = c->accel(x, y);
      g.x += k.x;
      g.y += k.y;
    }
    return g;
  }
  double mass() const override {
    double m = turned_->mass();
    for (const auto& c : clumps_) m += c->mass();
    return m;
  }
  double support_radius() const override { return INFINITY; }
  double extent() const override { return turned_->extent(); }
  double mass_outside_extent() const override { return turned_->mass_outside_extent(); }
  bool smooth() const override { return false; }
  std::string description() const override {
    std::string d = turned_->description();
    for (const auto& c : clumps_) d += " + " + c->description();
    return d;
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    // A turned base has no exact rectangle average of its own: adaptive cubature of the whole sigma.
    if (rot_ != 0) return AnalyticDisk::cell_average(xa, xb, ya, yb);
    double v = turned_->cell_average(xa, xb, ya, yb);
    for (const auto& c : clumps_) v += c->cell_average(xa, xb, ya, yb);
    return v;
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    double v = turned_->sector_average(ra, rb, pa, pb);
    for (const auto& c : clumps_) v += c->sector_average(ra, rb, pa, pb);
    return v;
  }

 private:
  std::string name_;
  std::unique_ptr<AnalyticDisk> turned_;
  double rot_;
  std::vector<std::unique_ptr<GaussianClump>> clumps_;
};

}  // namespace

Change make_change(const std::string& name, const AnalyticDisk& clumps, const AnalyticDisk& unit,
                   const CylindricalGrid& g) {
  const std::span<const Clump> none;
  Change c;
  if (name == "rotate-cell" || name == "rotate-0.01") {
    const double turn = name == "rotate-cell" ? g.hphi() : 0.01;
    c.description = fmt::format("clumps turned by {:.6g} rad = {:.3g} x hphi", turn, turn / g.hphi());
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, none);
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, turn, unit, none);
  } else if (name == "grow-clump") {
    Clump grown = growing_clump;
    grown.sigma0 *= growth;
    c.description = fmt::format("clumps + a clump (x,y,s) = ({},{},{}) whose amplitude grows from {} to {:.3g}",
                                grown.x, grown.y, grown.s, growing_clump.sigma0, grown.sigma0);
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, std::span(&growing_clump, 1));
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, 0.0, unit, std::span(&grown, 1));
  } else if (name == "new-clumps") {
    c.description = fmt::format("clumps + {} new clumps (s = 0.03 - 0.06, sigma0 = 2 - 4)", std::size(new_clumps));
    c.before = std::make_unique<ChangedDisk>(name + ":before", clumps, 0.0, unit, none);
    c.after = std::make_unique<ChangedDisk>(name + ":after", clumps, 0.0, unit, std::span(new_clumps));
  } else {
    std::string known;
    for (const auto& n : case_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown warm-start case '" + name + "' (known: " + known + ")");
  }
  return c;
}

}  // namespace study
}  // namespace diskgrav
