// The solver factory: the grids its named constructors derive, its refusals, and that both ways of
// building a solver give the same domain.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"

using namespace diskgrav;

namespace {

template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

CartesianOptions quick_cartesian() {
  CartesianOptions o;
  o.planner = Planner::estimate;
  o.threads = 1;
  return o;
}

CylindricalOptions quick_cylindrical() {
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.threads = 1;
  return o;
}

}  // namespace

TEST(SolverFactory, SquareAndCylinderDeriveTheGridOnce) {
  const SolverConfig sq = SolverConfig::square(4.0, 0.05, quick_cartesian());
  EXPECT_EQ(sq.kind, SolverKind::cartesian);
  EXPECT_EQ(sq.cartesian_grid.nx, 160);
  EXPECT_EQ(sq.cartesian_grid.x0, -4.0);
  EXPECT_EQ(sq.cell_size(), 0.05);
  EXPECT_EQ(sq.kept_radius(), 4.0 - 0.05);
  // nr = lround(radius / hr): 3.999 / 0.02 = 199.95 gives 200 rings, R = 4.0 (floor would give 199).
  const SolverConfig cyl = SolverConfig::cylinder(3.999, 0.02, 16, quick_cylindrical());
  EXPECT_EQ(cyl.cylindrical_grid.nr, 200);
  EXPECT_EQ(cyl.cell_size(), 0.02);
  EXPECT_EQ(cyl.kept_radius(), 200 * 0.02 - 2 * 0.02);
}

TEST(SolverFactory, SolversReportTheConfigsDomain) {
  const SolverConfig sq = SolverConfig::square(1.0, 0.125, quick_cartesian());
  const auto cart = make_solver(sq);
  EXPECT_EQ(cart->name(), "cartesian");
  EXPECT_EQ(cart->kept_radius(), sq.kept_radius());
  EXPECT_EQ(cart->cell_size({0.3, 0.4}), 0.125);
  const CartesianSolver concrete = make_concrete_solver<CartesianSolver>(sq);
  EXPECT_EQ(concrete.grid().nx, 16);
  const SolverConfig cyl = SolverConfig::cylinder(1.0, 0.0625, 16, quick_cylindrical());
  const auto c = make_solver(cyl);
  EXPECT_EQ(c->name(), "cylindrical");
  EXPECT_EQ(c->kept_radius(), 1.0 - 0.125);
  // max(hr, r hphi): at r = 1, hphi = 2 pi / 16 > hr.
  EXPECT_DOUBLE_EQ(c->cell_size({0.6, 0.8}), 2 * 3.141592653589793 / 16);
  EXPECT_EQ(c->cell_size({0, 0}), 0.0625);
}

TEST(SolverFactory, RefusesBadFieldsByName) {
  EXPECT_NE(input_error([] { SolverConfig::square(4.0, 0.03); }).find("must divide"), std::string::npos);
  EXPECT_NE(input_error([] { SolverConfig::square(4.0, 8.0 / 3); }).find("even number"), std::string::npos);
  SolverConfig c = SolverConfig::cylinder(1.0, 0.0625, 16, quick_cylindrical());
  c.cylindrical.omega = 2.0;
  EXPECT_NE(input_error([&] { c.validate(); }).find("omega"), std::string::npos);
  c.cylindrical.omega.reset();  // not given: each harmonic's optimum
  c.cylindrical.control.tol = 0;
  EXPECT_NE(input_error([&] { c.validate(); }).find("tolerance"), std::string::npos);
  c.cylindrical.control.tol = 1e-8;
  c.cylindrical.threads = -1;
  EXPECT_NE(input_error([&] { c.validate(); }).find("threads"), std::string::npos);
  EXPECT_NE(input_error([] { parse_solver_kind("spectral"); }).find("known: cartesian, cylindrical"), std::string::npos);
  // The concrete type must be the config's kind and precision.
  const SolverConfig sq = SolverConfig::square(1.0, 0.125, quick_cartesian());
  EXPECT_NE(input_error([&] { make_concrete_solver<CylindricalSolver>(sq); }).find("cartesian"), std::string::npos);
  EXPECT_NE(input_error([&] { make_concrete_solver<CartesianSolverSingle>(sq); }).find("double"), std::string::npos);
}

TEST(SolverFactory, PolarKindOnBothGrids) {
  PolarOptions o;
  o.planner = Planner::estimate;
  o.threads = 1;
  EXPECT_EQ(parse_solver_kind("polar"), SolverKind::polar);
  EXPECT_EQ(solver_kind_name(SolverKind::polar), "polar");
  // The cylinder's in-plane cells: the same kept radius and cell size as the cylindrical solver's.
  const SolverConfig cells = SolverConfig::cylinder(1.0, 0.0625, 16, quick_cylindrical());
  const SolverConfig uniform = SolverConfig::of_grid(PolarGrid::uniform(cells.cylindrical_grid), o);
  const auto u = make_solver(uniform);
  EXPECT_EQ(u->name(), "polar");
  EXPECT_EQ(u->kept_radius(), cells.kept_radius());
  EXPECT_EQ(uniform.kept_radius(), cells.kept_radius());
  EXPECT_DOUBLE_EQ(u->cell_size({0.6, 0.8}), make_solver(cells)->cell_size({0.6, 0.8}));
  EXPECT_EQ(uniform.cell_size(), 0.0625);
  EXPECT_EQ(u->cell_count(), 16u * 16u);
  const PolarSolver concrete = make_concrete_solver<PolarSolver>(
      SolverConfig::of_grid(PolarGrid::logarithmic(16, 8, 0.1, 1.0), o));
  EXPECT_EQ(concrete.grid().nr, 16);
  EXPECT_NEAR(concrete.kept_radius(), 0.1 * std::pow(10.0, 15.0 / 16), 1e-12);  // the last ring's inner edge
  EXPECT_NE(input_error([&] { make_concrete_solver<CylindricalSolver>(uniform); }).find("polar"), std::string::npos);
  SolverConfig bad = uniform;
  bad.polar.kernel = {PolarKernel::plummer_rr, 0};
  EXPECT_NE(input_error([&] { bad.validate(); }).find("softening"), std::string::npos);
  bad = uniform;
  bad.polar_grid.nphi = 15;
  EXPECT_NE(input_error([&] { bad.validate(); }).find("nphi"), std::string::npos);
}

// A user's solve control (docs/cli.md "diskgrav potential"): a tolerance in (0, 1), at most
// SolveControl::max_sweeps sweeps in either mode, omega given in (0, 2) with no sentinel (NaN refused
// too), and Cartesian cells at most max_cell_aspect from square.
TEST(SolverFactory, RefusesTheSolveControlOutsideItsStatedRanges) {
  const SolverConfig good = SolverConfig::cylinder(1.0, 0.0625, 16, quick_cylindrical());
  EXPECT_NO_THROW(good.validate());
  for (double tol : {1.0, 10.0, std::nan(""), double(INFINITY)}) {
    SolverConfig c = good;
    c.cylindrical.control.tol = tol;
    EXPECT_NE(input_error([&] { c.validate(); }).find("tolerance"), std::string::npos) << tol;
  }
  SolverConfig c = good;
  c.cylindrical.control.budget = SolveControl::max_sweeps;
  EXPECT_NO_THROW(c.validate());
  c.cylindrical.control.budget = SolveControl::max_sweeps + 1;
  EXPECT_NE(input_error([&] { c.validate(); }).find("at most 1000000"), std::string::npos);
  c = good;
  c.cylindrical.control.max_iter = 1'000'000'000'000;
  EXPECT_NE(input_error([&] { c.validate(); }).find("at most 1000000"), std::string::npos);
  for (double w : {0.0, 2.0, std::nan("")}) {
    c = good;
    c.cylindrical.omega = w;
    EXPECT_NE(input_error([&] { c.validate(); }).find("omega"), std::string::npos) << w;
  }
  c = good;
  c.cylindrical.omega = 1.5;
  EXPECT_NO_THROW(c.validate());
  const CartesianGrid wide{16, 16, -8e6, -0.4, 1e6, 0.05};
  EXPECT_NE(input_error([&] { SolverConfig::of_grid(wide).validate(); }).find("aspect ratio"), std::string::npos);
  const CartesianGrid fine{16, 16, -1.6, -0.8, 0.2, 0.1};
  EXPECT_NO_THROW(SolverConfig::of_grid(fine).validate());
}
