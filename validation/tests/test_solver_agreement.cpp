// The two solvers agree: at common sample points inside an off-centre-clumps disk, the Cartesian and
// the cylindrical potentials differ by no more than the sum of their own error estimates, each a
// Richardson estimate from two resolutions (issue 3 "Tests").
#include <gtest/gtest.h>

#include <cmath>

#include "diskgrav/accuracy.hpp"

namespace diskgrav {
namespace {

std::vector<double> sampled(GravitySolver& solver, const std::vector<double>& sigma, const std::vector<Vec2>& pts) {
  solver.load_grid(sigma);
  solver.solve();
  solver.solve_accelerations();
  std::vector<double> phi(pts.size());
  std::vector<Vec2> g(pts.size());
  solver.interpolate(pts, phi, g);
  return phi;
}

std::vector<double> cartesian_at(const AnalyticDisk& disk, int n, const std::vector<Vec2>& pts) {
  const CartesianGrid grid = CartesianGrid::square(n, disk.extent());
  CartesianSolver solver(grid, {{KernelKind::lattice}, AccelMethod::finite_difference, 0, Planner::estimate});
  return sampled(solver, reference_on(disk, grid).sigma_point, pts);
}

std::vector<double> cylindrical_at(const AnalyticDisk& disk, int n, const std::vector<Vec2>& pts) {
  const CylindricalGrid grid = matched_cylinder(disk, n);
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.multipole_order = 16;  // the boundary error, invisible to Richardson, far below the interior error
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(grid, o);
  return sampled(solver, reference_on(disk, grid).sigma_average, pts);
}

TEST(SolverAgreement, CartesianAndCylindricalAgreeWithinTheirRichardsonEstimates) {
  const auto disk = make_disk("clumps");
  // Common sample points where each solver's Richardson estimate is sound: the bilinear interpolation
  // error depends on where a point sits inside its cell, so the points sit at the same place in the
  // coarse and the fine cells of both solvers: on the four half-axes at whole multiples of the coarse
  // step (cell corners of both Cartesian grids, radial faces and angular faces of both cylinders).
  const int coarse = 128;
  const double h = 2 * disk->extent() / coarse;
  std::vector<Vec2> pts;
  for (int a = 1; a * h < 0.85; ++a)
    for (Vec2 dir : {Vec2{1, 0}, Vec2{0, 1}, Vec2{-1, 0}, Vec2{0, -1}}) pts.push_back({a * h * dir.x, a * h * dir.y});
  const auto cart_coarse = cartesian_at(*disk, coarse, pts), cart_fine = cartesian_at(*disk, 2 * coarse, pts);
  const auto cyl_coarse = cylindrical_at(*disk, coarse, pts), cyl_fine = cylindrical_at(*disk, 2 * coarse, pts);
  // Each solver's error estimate is Roache's grid convergence index for two grids,
  // GCI = Fs |phi_fine - phi_coarse| / (2^p - 1), p = 2 (bilinear interpolation and the cylindrical
  // discretisation are second order; the lattice kernel's Phi is third order, so p = 2 is
  // conservative), with the safety factor Fs = 3 recommended for two-grid studies.
  auto gci = [](double fine, double coarse) {
    constexpr double safety = 3, refinement_p = 4;  // Fs and 2^p
    return safety * std::abs(fine - coarse) / (refinement_p - 1);
  };
  int worse = 0;
  double worst_ratio = 0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const double est_cart = gci(cart_fine[p], cart_coarse[p]), est_cyl = gci(cyl_fine[p], cyl_coarse[p]);
    const double diff = std::abs(cart_fine[p] - cyl_fine[p]);
    worst_ratio = std::max(worst_ratio, diff / (est_cart + est_cyl));
    worse += diff > est_cart + est_cyl;
    // Each estimate bounds that solver's true error (the exact Phi is known here).
    const double exact = disk->phi(pts[p].x, pts[p].y);
    EXPECT_LE(std::abs(cart_fine[p] - exact), est_cart) << "Cartesian at (" << pts[p].x << ", " << pts[p].y << ")";
    EXPECT_LE(std::abs(cyl_fine[p] - exact), est_cyl) << "cylindrical at (" << pts[p].x << ", " << pts[p].y << ")";
  }
  RecordProperty("worst_difference_over_estimate", std::to_string(worst_ratio));
  EXPECT_EQ(worse, 0) << "worst |Cartesian - cylindrical| / (sum of Richardson estimates) = " << worst_ratio;
}

}  // namespace
}  // namespace diskgrav
