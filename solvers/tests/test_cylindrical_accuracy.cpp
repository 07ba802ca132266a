// Cylindrical solver: the in-plane and interior potential against exact ones, its second order and
// the softened read-out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cylindrical_test_util.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"

namespace diskgrav {
namespace {
using namespace testing;

TEST(CylindricalSolver, KuzminInteriorFieldMatchesExact) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  const CylindricalGrid g{32, 8, 4 * a / 32};
  auto o = exact_boundary_options(*disk);
  o.control.method = SolveMethod::direct;
  CylindricalSolver solver(g, o);
  solver.load_profile(*disk);
  solver.solve();
  // Every level z_j of the 3D solution against Phi(R, z) = -M / sqrt(R^2 + (a + z)^2).
  std::vector<double> level(g.cells());
  double worst = 0;
  for (int j = 0; j < solver.domain().nz; ++j) {
    const double z = solver.domain().zc(j);
    solver.potential_at_height(z, level);
    for (std::size_t c = 0; c < g.cells(); ++c) {
      const Vec2 p = solver.cell_centre(c);
      worst = std::max(worst, std::abs(level[c] - disk->phi3d(p.x, p.y, z)));
    }
  }
  EXPECT_LE(worst / std::abs(disk->phi(0, 0)), 1e-3);
}

TEST(CylindricalSolver, KuzminInPlaneSecondOrder) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  Errors phi_err[2], gr_err[2];
  for (int level = 0; level < 2; ++level) {
    const int nr = 32 << level;  // hr = hz halved
    const CylindricalGrid g{nr, 8, 4 * a / nr};
    auto o = exact_boundary_options(*disk);
    o.control.method = SolveMethod::direct;
    CylindricalSolver solver(g, o);
    solver.load_profile(*disk);
    solver.solve();
    solver.solve_accelerations();
    phi_err[level] = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
    gr_err[level] = plane_errors(solver, solver.accel(0), [&](double x, double y) {
      const Vec2 gx = disk->accel(x, y);
      return (gx.x * x + gx.y * y) / std::hypot(x, y);
    });
  }
  const double phi_order = std::log2(phi_err[0].max_rel / phi_err[1].max_rel);
  const double gr_order = std::log2(gr_err[0].max_rel / gr_err[1].max_rel);
  EXPECT_GE(phi_order, 1.8) << phi_err[0].max_rel << " -> " << phi_err[1].max_rel;
  EXPECT_LE(phi_err[1].max_rel, 1e-3);
  EXPECT_GE(gr_order, 1.8) << gr_err[0].max_rel << " -> " << gr_err[1].max_rel;
  EXPECT_LE(gr_err[1].max_rel, 2e-3);
}

TEST(CylindricalSolver, SofteningReadsThePotentialAtHeightEps) {
  const auto disk = make_disk("kuzmin");
  const double a = kuzmin_scale(*disk);
  const CylindricalGrid g{32, 8, 4 * a / 32};
  auto o = exact_boundary_options(*disk);
  o.control.method = SolveMethod::direct;
  o.softening = 2.3 * g.hr;  // between two cell centres
  CylindricalSolver solver(g, o);
  solver.load_profile(*disk);
  solver.solve();
  // The thin disk softened as 1/sqrt(r^2 + eps^2) is the potential at height eps.
  const auto err =
      plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi3d(x, y, o.softening); });
  EXPECT_LE(err.max_rel, 4e-3);  // the in-plane error of this grid is 3e-3
  // And it differs from the unsoftened in-plane potential by far more than that.
  const auto plain = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
  EXPECT_GE(plain.max_rel, 0.05);
}

TEST(CylindricalSolver, ClumpsNonAxisymmetricWithinBound) {
  const auto disk = make_disk("clumps");       // off-centre Gaussian clumps on a Maclaurin-type disk of radius 1
  const CylindricalGrid g{64, 128, 2.0 / 64};  // the paper's cylinder: twice the disk radius
  CylindricalSolver solver(g, test_options());
  solver.load_profile(*disk);
  const SolveReport& report = solver.solve();
  EXPECT_TRUE(report.converged);
  EXPECT_LE(report.residual, solver.control().tol);
  const auto err = plane_errors(solver, solver.phi(), [&](double x, double y) { return disk->phi(x, y); });
  EXPECT_LE(err.l2_rel, 2e-3);
  EXPECT_LE(err.max_rel, 3e-2);
  // The clumps put real content into m > 0, which needed sweeps of its own.
  EXPECT_GT(solver.harmonic_status(3).iterations, 0);
  EXPECT_GT(solver.harmonic_status(0).iterations, solver.harmonic_status(20).iterations);
}

}  // namespace
}  // namespace diskgrav
