// The multipole boundary of the cylindrical solver: order two is MacCullagh's, higher orders converge
// to the direct sum (also about the axis for a drifted disk) and make the solve more accurate; mass
// reaching the outer ring is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cylindrical_test_util.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/multipole_boundary.hpp"

namespace diskgrav {
namespace {
using namespace testing;

TEST(MultipoleBoundary, OrderTwoIsMacCullagh) {
  const CylindricalGrid g{16, 24, 1.0 / 16};
  const auto sigma = random_density(g, 10, 4);
  MultipoleExpansion e(2);
  e.compute(g, sigma);
  // Phi = -M/rho - (Ix + Iy + Iz - 3 I0) / (2 rho^3) about the centre of mass, I0 about the line to the
  // point, from the cell masses.
  for (const auto& p : {std::array<double, 3>{1.3, 0.4, 0.2}, {-0.7, 1.1, 0.9}, {0.1, -0.2, 1.6}}) {
    const double dx = p[0] - e.centre().x, dy = p[1] - e.centre().y, dz = p[2];
    const double rho = std::sqrt(dx * dx + dy * dy + dz * dz);
    double M = 0, Ix = 0, Iy = 0, Iz = 0, I0 = 0;
    for (int k = 0; k < g.nphi; ++k)
      for (int i = 0; i < g.nr; ++i) {
        const double q = sigma[k * g.nr + i] * g.cell_area(i);
        const double x = g.rc(i) * std::cos(g.phic(k)) - e.centre().x, y = g.rc(i) * std::sin(g.phic(k)) - e.centre().y;
        const double along = (x * dx + y * dy) / rho;
        M += q;
        Ix += q * y * y;
        Iy += q * x * x;
        Iz += q * (x * x + y * y);
        I0 += q * (x * x + y * y - along * along);
      }
    const double maccullagh = -M / rho - (Ix + Iy + Iz - 3 * I0) / (2 * rho * rho * rho);
    EXPECT_NEAR(e.potential(p[0], p[1], p[2]), maccullagh, 1e-13 * std::abs(maccullagh));
  }
  double mass = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) mass += sigma[k * g.nr + i] * g.cell_area(i);
  EXPECT_NEAR(e.mass(), mass, 1e-14);
}

// The boundary the expansion approximates: the potential of the cell masses summed directly.
double direct_boundary(const CylindricalGrid& g, const std::vector<double>& sigma, double r, double phi, double z) {
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  double p = 0;
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const double q = sigma[k * g.nr + i] * g.cell_area(i);
      if (q == 0) continue;
      const double dx = x - g.rc(i) * std::cos(g.phic(k)), dy = y - g.rc(i) * std::sin(g.phic(k));
      p -= q / std::sqrt(dx * dx + dy * dy + z * z);
    }
  return p;
}

TEST(MultipoleBoundary, HigherOrdersConvergeToTheDirectSum) {
  const CylindricalGrid g{16, 24, 1.0 / 16};
  const auto sigma = random_density(g, 10, 6);
  double previous = INFINITY;
  for (int order : {0, 2, 4, 8, 16}) {
    MultipoleExpansion e(order);
    e.compute(g, sigma);
    const double exact = direct_boundary(g, sigma, 1.0, 0.3, 0.1);
    const double err = std::abs(e.potential(std::cos(0.3), std::sin(0.3), 0.1) - exact) / std::abs(exact);
    EXPECT_LT(err, previous) << "order " << order;
    previous = err;
  }
  EXPECT_LT(previous, 1e-5);
}

// A disk drifted off the axis (rings i < 10 of 16 filled, a clump in one sector of ring 8 that moves
// the centre of mass about 0.1 off the axis, and a light ring 13 out to r = 0.875, as stray particles
// near the removal radius): the sphere about the centre of mass that holds all the mass reaches the side
// face, so the expansion about it is refused, while all the mass lies inside R. compute(domain, ...)
// expands about the axis instead; that series converges to the direct sum too.
TEST(MultipoleBoundary, DriftedDiskIsExpandedAboutTheAxis) {
  const CylinderDomain d{{16, 24, 1.0 / 16}, 16, 1.0 / 16};
  const CylindricalGrid& g = d.plane;
  auto sigma = random_density(g, 10, 8);
  sigma[8] += 20.0;  // k = 0, i = 8
  for (int k = 0; k < g.nphi; ++k) sigma[static_cast<std::size_t>(k) * g.nr + 13] = 0.01 * (1 + k % 3);
  std::vector<double> side(static_cast<std::size_t>(g.nphi) * d.nz), top(g.cells());
  MultipoleExpansion about_mass(2);
  about_mass.compute(g, sigma);
  ASSERT_GT(std::hypot(about_mass.centre().x, about_mass.centre().y), 1.0 / 16);
  EXPECT_THROW(about_mass.evaluate_boundary(d, side, top), SolveError);
  double previous = INFINITY;
  for (int order : {2, 4, 8, 16}) {
    MultipoleExpansion e(order);
    e.compute(d, sigma);
    EXPECT_EQ(e.centre().x, 0.0);
    EXPECT_EQ(e.centre().y, 0.0);
    EXPECT_LT(e.mass_radius(), g.radius());
    ASSERT_NO_THROW(e.evaluate_boundary(d, side, top));
    double err = 0, scale = 0;
    for (int k = 0; k < g.nphi; ++k)
      for (int j = 0; j < d.nz; ++j) {
        const double exact = direct_boundary(g, sigma, g.radius(), g.phic(k), d.zc(j));
        err = std::max(err, std::abs(side[static_cast<std::size_t>(k) * d.nz + j] - exact));
        scale = std::max(scale, std::abs(exact));
      }
    std::printf("order %d about the axis: side-face error %.2e of max |Phi|\n", order, err / scale);
    EXPECT_LT(err / scale, previous) << "order " << order;
    previous = err / scale;
  }
  EXPECT_LT(previous, 1e-3);
  // A disk on the axis keeps its centre of mass: the same call changes nothing there.
  const auto centred = random_density(g, 10, 6);
  MultipoleExpansion a(2), b(2);
  a.compute(g, centred);
  b.compute(d, centred);
  EXPECT_EQ(a.centre().x, b.centre().x);
  EXPECT_EQ(a.centre().y, b.centre().y);
  EXPECT_EQ(a.potential(1.0, 0.3, 0.2), b.potential(1.0, 0.3, 0.2));
}

TEST(CylindricalSolver, HigherMultipoleOrderIsMoreAccurate) {
  // A tight cylinder (1.25 disk radii), where the order-2 boundary error dominates.
  const auto disk = make_disk("clumps");
  const CylindricalGrid g{40, 64, 1.25 / 40};
  const auto sigma = cell_averages(*disk, g);
  auto o = test_options();
  o.control.method = SolveMethod::direct;
  o.exact_boundary = [&](double r, double phi, double z) { return direct_boundary(g, sigma, r, phi, z); };
  const auto reference = direct_phi(g, o, sigma);  // the same grid with the boundary of infinite order
  o.exact_boundary = nullptr;
  double previous = INFINITY, first_vs_exact = 0, last_vs_exact = 0;
  for (int order : {2, 4, 8}) {
    o.multipole_order = order;
    CylindricalSolver solver(g, o);
    solver.load_grid(sigma);
    solver.solve();
    const double boundary_error = max_rel_diff(solver.phi(), reference);
    EXPECT_LT(boundary_error, 0.5 * previous) << "order " << order;
    previous = boundary_error;
    const double vs_exact =
        plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); }).l2_rel;
    (order == 2 ? first_vs_exact : last_vs_exact) = vs_exact;
  }
  EXPECT_LT(last_vs_exact, 0.7 * first_vs_exact);
}

TEST(CylindricalSolver, MassReachingTheOuterRingIsRefused) {
  const CylindricalGrid g{16, 16, 1.0 / 16};
  auto sigma = random_density(g, 10, 9);
  sigma[5 * g.nr + g.nr - 1] = 0.5;  // one cell of the outermost ring
  CylindricalSolver solver(g, test_options());
  solver.load_grid(sigma);
  try {
    solver.solve();
    FAIL() << "expected SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("outermost ring"), std::string::npos) << e.what();
  }
  // An off-centre mass inside R whose centre of mass is far from the axis (the sphere about it that
  // holds the mass crosses the side face) is not refused: the boundary is expanded about the axis
  // (MultipoleBoundary.DriftedDiskIsExpandedAboutTheAxis).
  std::vector<double> lopsided(g.cells(), 0.0);
  for (int k = 0; k < 3; ++k) lopsided[k * g.nr + 13] = 1.0;
  solver.load_grid(lopsided);
  ASSERT_NO_THROW(solver.solve());
  for (const double v : solver.phi()) ASSERT_TRUE(std::isfinite(v) && v < 0);
}

}  // namespace
}  // namespace diskgrav
