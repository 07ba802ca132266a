// Independent numerics of the analytic-disk tests, written without the library's code: tanh-sinh
// quadrature, ring-quadrature potentials of axisymmetric profiles, the clumps disk's potential as a
// sum of its components, the area of a disk inside a rectangle, and midpoint sums.
#pragma once
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"

namespace diskgrav::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Tanh-sinh quadrature on [a, b] (levels doubled until two agree to tol): insensitive to algebraic
// and logarithmic singularities at the ends.
double tanh_sinh(const std::function<double(double)>& f, double a, double b, double tol = 1e-13);
// int_0^inf f over the pieces between sorted breaks (the last piece [b_n, inf) mapped by R = b_n / u).
double integrate_radially(const std::function<double(double)>& f, std::vector<double> breaks, bool infinite);

// An axisymmetric disk as the test knows it, written independently of the library.
struct RadialProfile {
  std::function<double(double)> sigma;
  std::vector<double> breaks;  // radii where sigma is not smooth or changes scale
  bool infinite;
};

RadialProfile maclaurin_profile(double sigma0, double a);
RadialProfile maclaurin32_profile(double sigma0, double a);
RadialProfile gaussian_profile(double sigma0, double s);
// The named disk's profile (the axisymmetric ones with a potential).
RadialProfile profile_of(const std::string& name);

// Phi(R) by ring quadrature: -int sigma(R') R' dR' int dphi / |x - x'|.
double ring_potential(const RadialProfile& p, double R);
// Mass by quadrature of 2 pi sigma R.
double ring_mass(const RadialProfile& p);

// The clumps as the test knows them: maclaurin32 plus Gaussians (x, y, s, sigma0).
struct Clump {
  double x, y, s, sigma0;
};
constexpr Clump kClumps[] = {{0.45, 0.20, 0.05, 3.0}, {-0.30, 0.50, 0.08, 2.0}, {0.10, -0.60, 0.04, 4.0}};
// Phi of the clumps disk as the sum of its components' ring potentials.
double clumps_ring_potential(double x, double y);

// Area of the disk x^2 + y^2 < a^2 inside [xa, xb] x [ya, yb], exact.
double covered_area(double a, double xa, double xb, double ya, double yb);
// Mean of sigma over a cell by an n x n midpoint sum.
double midpoint_mean(const AnalyticDisk& d, double xa, double xb, double ya, double yb, int n);
// The named disks with an exact potential.
std::vector<std::string> disks_with_potential();

}  // namespace diskgrav::test
