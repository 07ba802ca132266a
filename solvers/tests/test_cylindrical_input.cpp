// Cylindrical solver: invalid options and grids are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cylindrical_test_util.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {
using namespace testing;

TEST(CylindricalSolver, InvalidOptionsAreRefused) {
  const CylindricalGrid g{16, 16, 1.0 / 16};
  auto with = [&](auto change) {
    auto o = test_options();
    change(o);
    return o;
  };
  EXPECT_THROW(CylindricalSolver(CylindricalGrid{16, 15, 0.1}, test_options()), InputError);  // odd nphi
  EXPECT_THROW(CylindricalSolver(CylindricalGrid{16, 16, -0.1}, test_options()), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.tol = 0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.tol = -1e-6; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.control.max_iter = 0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.multipole_order = MultipoleExpansion::max_order + 1; })),
               InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.softening = 2.0; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 2; })), InputError);
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 17; })), InputError);  // odd
  EXPECT_THROW(CylindricalSolver(g, with([](auto& o) { o.nz = 10, o.hz = 0.1, o.zmax = 2.0; })), InputError);
  const CylindricalSolver tall(g, with([](auto& o) { o.zmax = 2.0; }));
  EXPECT_EQ(tall.domain().nz, 32);
  CylindricalSolver solver(g, test_options());
  auto sigma = random_density(g, 8, 1);
  sigma[3] = -1;
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  sigma[3] = std::nan("");
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  sigma.pop_back();
  EXPECT_THROW(solver.load_grid(sigma), InputError);
  const double x[] = {0.0, 0.99}, y[] = {0.0, 0.0}, m[] = {1.0, 1.0};
  EXPECT_THROW(solver.deposit({x, y, m}), SolveError);
  const double mm[] = {-1.0, 1.0};
  EXPECT_THROW(solver.deposit({x, y, mm}), InputError);  // the first bad particle's error: its mass
}

}  // namespace
}  // namespace diskgrav
