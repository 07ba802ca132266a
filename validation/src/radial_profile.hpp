// A radial profile of the analytic disks (G = 1): sigma, the enclosed and outer mass, the exact
// in-plane potential, and what the cubature must know about where sigma is not analytic; the
// profiles themselves (docs/analytic-disks.md) are made by the make_* functions.
#pragma once
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace diskgrav::analytic {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

class Profile {
 public:
  virtual ~Profile() = default;
  virtual double sigma(double r2) const = 0;  // sigma at squared radius r2
  virtual double inner(double r2) const = 0;  // S(r) = int_0^r sigma s ds, accurate where small
  virtual double outer(double r2) const = 0;  // T(r) = int_r^inf sigma s ds, accurate where small
  virtual double total() const = 0;           // int_0^inf sigma s ds = mass / (2 pi)
  virtual bool has_potential() const { return true; }
  virtual double phi(double r) const = 0;
  virtual double dphi_dr(double r) const = 0;
  virtual bool has_phi3d() const { return false; }
  virtual double phi3d(double, double) const { throw std::logic_error("phi3d not available"); }
  virtual std::string describe() const = 0;
  // sum_j wy_j sum_i wx_i sigma(dx_i^2 + dy_j^2): the tensor Gauss rule on a cell, in coordinates
  // relative to the centre (overridden where sigma separates).
  virtual double tensor_sum(const double* dx, const double* dy, const double* w, int n) const {
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      const double dy2 = dy[j] * dy[j];
      double row = 0;
      for (int i = 0; i < n; ++i) row += w[i] * sigma(dx[i] * dx[i] + dy2);
      sum += w[j] * row;
    }
    return sum;
  }

  // Geometry for the cubature.
  double support = kInf;  // sigma = 0 for r >= support
  double hole = 0;        // sigma = 0 for r <= hole
  bool smooth = true;     // sigma infinitely differentiable in the plane
  double scale = kInf;    // width over which an entire sigma varies (a Gaussian's s), else inf
  // Values of r^2 where sigma, S or T are not analytic: rims (> 0, kinks or edges), a cusp at the
  // centre (0), complex poles (< 0, e.g. Kuzmin's -a^2). rims holds the square roots of the
  // positive ones.
  std::vector<double> singular_r2, rims;

 protected:
  void set_singular(std::vector<double> r2) {
    singular_r2 = std::move(r2);
    for (double v : singular_r2)
      if (v > 0) rims.push_back(std::sqrt(v));
  }
};

// Maclaurin (Kalnajs) sigma0 sqrt(1 - R^2/a^2) (k = 1) or sigma0 (1 - R^2/a^2)^(3/2) (k = 3).
std::unique_ptr<Profile> make_maclaurin(double sigma0, double a, int k);
// Uniform sigma0 for R < a.
std::unique_ptr<Profile> make_uniform(double sigma0, double a);
// Gaussian sigma0 exp(-R^2/(2 s^2)).
std::unique_ptr<Profile> make_gaussian(double sigma0, double s);
// Exponential (Freeman) sigma0 exp(-R/Rd).
std::unique_ptr<Profile> make_exponential(double sigma0, double rd);
// Kuzmin a M / (2 pi (R^2 + a^2)^(3/2)).
std::unique_ptr<Profile> make_kuzmin(double mass, double a);
// Ring bump A cos^2(pi (R - Rc) / w) for |R - Rc| < w/2; density only.
std::unique_ptr<Profile> make_ring_bump(double amp, double rc, double width);

}  // namespace diskgrav::analytic
