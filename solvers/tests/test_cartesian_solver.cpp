// Cartesian convolution solver: exactness against direct summation, linearity, translation, symmetry,
// the deposit/interpolation pair (no self-force), and the refusal of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/direct_sum.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"
#include "lone_particle.hpp"
#include "serial_cic_deposit.hpp"

namespace diskgrav {
namespace {

// A non-square grid with hx != hy, as the exactness test requires.
const CartesianGrid grid37x23{37, 23, -1.3, -0.7, 0.07, 0.045};

std::vector<double> random_density(const CartesianGrid& g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> s(g.cells());
  for (double& v : s) v = u(rng);
  return s;
}

double max_abs(std::span<const double> a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

double max_rel_diff(std::span<const double> a, std::span<const double> b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d / max_abs(b);
}

CartesianOptions options_for(KernelKind kind, AccelMethod accel = AccelMethod::kernel) {
  CartesianOptions o;
  o.kernel = {kind, kind == KernelKind::softened ? 0.1 : 0.0};
  o.accel = accel;
  o.planner = Planner::estimate;
  return o;
}

class EveryKernel : public ::testing::TestWithParam<KernelKind> {};

TEST_P(EveryKernel, ConvolutionEqualsDirectSum) {
  const auto o = options_for(GetParam());
  CartesianSolver solver(grid37x23, o);
  const auto sigma = random_density(grid37x23, 7);
  solver.load_grid(sigma);
  solver.solve();
  solver.solve_accelerations();
  const DirectSum direct = direct_sum(grid37x23, o.kernel, sigma);
  EXPECT_LE(max_rel_diff(solver.phi(), direct.phi), 1e-12);
  EXPECT_LE(max_rel_diff(solver.accel(0), direct.gx), 1e-12);
  EXPECT_LE(max_rel_diff(solver.accel(1), direct.gy), 1e-12);
}

// Single precision (fftwf): the same convolution to float round-off, and visibly not double.
TEST_P(EveryKernel, SinglePrecisionEqualsDirectSumToFloatRoundOff) {
  auto o = options_for(GetParam());
  o.precision = Precision::single_precision;
  const auto solver = make_cartesian_solver(grid37x23, o);
  EXPECT_NE(solver->options().find("precision=single"), std::string::npos);
  const auto sigma = random_density(grid37x23, 7);
  solver->load_grid(sigma);
  solver->solve();
  solver->solve_accelerations();
  const DirectSum direct = direct_sum(grid37x23, o.kernel, sigma);
  const double phi_err = max_rel_diff(solver->phi(), direct.phi);
  EXPECT_LE(phi_err, 2e-6);
  EXPECT_GT(phi_err, 1e-10);  // float transforms, not double ones
  EXPECT_LE(max_rel_diff(solver->accel(0), direct.gx), 2e-6);
  EXPECT_LE(max_rel_diff(solver->accel(1), direct.gy), 2e-6);
}

TEST_P(EveryKernel, PotentialIsLinearInDensity) {
  CartesianSolver solver(grid37x23, options_for(GetParam()));
  const auto s1 = random_density(grid37x23, 1), s2 = random_density(grid37x23, 2);
  auto phi_of = [&](const std::vector<double>& s) {
    solver.load_grid(s);
    solver.solve();
    return std::vector<double>(solver.phi().begin(), solver.phi().end());
  };
  const auto p1 = phi_of(s1), p2 = phi_of(s2);
  std::vector<double> mix(s1.size());
  for (std::size_t c = 0; c < mix.size(); ++c) mix[c] = 2.5 * s1[c] + 0.75 * s2[c];
  const auto pm = phi_of(mix);
  std::vector<double> expected(mix.size());
  for (std::size_t c = 0; c < mix.size(); ++c) expected[c] = 2.5 * p1[c] + 0.75 * p2[c];
  EXPECT_LE(max_rel_diff(pm, expected), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Kernels, EveryKernel,
                         ::testing::Values(KernelKind::paper, KernelKind::cell_average,
                                           KernelKind::integrated, KernelKind::lattice,
                                           KernelKind::softened),
                         [](const auto& info) {
                           std::string n(kernel_name(info.param));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(CartesianSolver, TranslatingDensityByWholeCellsTranslatesPhi) {
  const CartesianGrid g{40, 30, 0, 0, 0.05, 0.08};
  CartesianSolver solver(g, options_for(KernelKind::lattice));
  // A blob confined to i < 30, j < 22, then the same blob moved by (+7, +5) cells.
  std::vector<double> a(g.cells(), 0.0), b(g.cells(), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int j = 2; j < 22; ++j)
    for (int i = 3; i < 30; ++i) {
      const double v = u(rng);
      a[j * g.nx + i] = v;
      b[(j + 5) * g.nx + i + 7] = v;
    }
  solver.load_grid(a);
  solver.solve();
  const std::vector<double> pa(solver.phi().begin(), solver.phi().end());
  solver.load_grid(b);
  solver.solve();
  double worst = 0;
  for (int j = 0; j + 5 < g.ny; ++j)
    for (int i = 0; i + 7 < g.nx; ++i)
      worst = std::max(worst, std::abs(solver.phi()[(j + 5) * g.nx + i + 7] - pa[j * g.nx + i]));
  EXPECT_LE(worst / max_abs(pa), 1e-13);
}

TEST(CartesianSolver, CentredDiskHasMirrorSymmetricPotential) {
  const CartesianGrid g = CartesianGrid::square(48, 1.0);
  CartesianSolver solver(g, options_for(KernelKind::integrated));
  std::vector<double> s(g.cells());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double r2 = g.xc(i) * g.xc(i) + g.yc(j) * g.yc(j);
      s[j * g.nx + i] = r2 < 0.8 ? std::sqrt(0.8 - r2) : 0.0;
    }
  solver.load_grid(s);
  solver.solve();
  solver.solve_accelerations();
  const auto phi = solver.phi();
  const auto gx = solver.accel(0), gy = solver.accel(1);
  double dphi = 0, dg = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i, mx = j * g.nx + (g.nx - 1 - i), my = (g.ny - 1 - j) * g.nx + i;
      const int t = i * g.nx + j;  // transpose: the square grid is symmetric under x <-> y
      dphi = std::max({dphi, std::abs(phi[c] - phi[mx]), std::abs(phi[c] - phi[my]), std::abs(phi[c] - phi[t])});
      dg = std::max({dg, std::abs(gx[c] + gx[mx]), std::abs(gy[c] + gy[my]), std::abs(gx[c] - gy[t])});
    }
  EXPECT_LE(dphi / max_abs(phi), 1e-13);
  EXPECT_LE(dg / max_abs(gx), 1e-12);
}

class BothAccelMethods : public ::testing::TestWithParam<AccelMethod> {};

TEST_P(BothAccelMethods, LoneParticleFeelsNoSelfForce) {
  const CartesianGrid g{32, 24, -1, -0.75, 1.0 / 16, 1.0 / 16};
  CartesianSolver solver(g, options_for(KernelKind::lattice, GetParam()));
  const auto p = testing::lone_particle(solver, 0.1234, -0.0567);
  EXPECT_NEAR(p.mass, 1.0, 1e-14);
  // Scale: the pull of that unit mass on a point one cell away.
  const double scale = 1.0 / (g.hx * g.hx);
  EXPECT_LE(p.force / scale, 1e-13);
  EXPECT_LT(p.phi, 0);
}

INSTANTIATE_TEST_SUITE_P(Accel, BothAccelMethods,
                         ::testing::Values(AccelMethod::finite_difference, AccelMethod::kernel),
                         [](const auto& info) { return info.param == AccelMethod::kernel ? "kernel" : "fd"; });

TEST(CartesianSolver, DepositOutsideTheGridIsRefused) {
  const CartesianGrid g = CartesianGrid::square(16, 1.0);
  CartesianSolver solver(g, options_for(KernelKind::paper));
  const double x[] = {0.0, 0.99}, y[] = {0.0, 0.0}, m[] = {1.0, 1.0};
  EXPECT_THROW(solver.deposit({x, y, m}), SolveError);
}

// The deposit runs row by row on threads (line_buckets.hpp) but must add every cell's charges in particle order,
// as a serial loop does: the loaded grid, and so phi, bit for bit those of the serial sums, on 1 and 2
// threads. 4000 particles in random order put about 5 in each cell, from all four stencil roles.
TEST(CartesianSolver, ThreadedDepositIsTheSerialDepositBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(grid37x23.xc(0), grid37x23.xc(grid37x23.nx - 1)),
      uy(grid37x23.yc(0), grid37x23.yc(grid37x23.ny - 1)), um(0.1, 1.0);
  std::vector<double> x(4000), y(4000), m(4000);
  for (std::size_t n = 0; n < m.size(); ++n) {
    x[n] = ux(rng);
    y[n] = uy(rng);
    m[n] = um(rng);
  }
  const std::vector<double> serial = testing::serial_cic_deposit(grid37x23, x, y, m);
  for (int threads : {1, 2}) {
    auto o = options_for(KernelKind::paper);
    o.threads = threads;
    CartesianSolver solver(grid37x23, o);
    EXPECT_EQ(testing::cells_where_deposit_differs(solver, serial, {x, y, m}), 0u) << threads << " threads";
  }
}

TEST(CartesianSolver, BadDensityIsRefused) {
  CartesianSolver solver(grid37x23, options_for(KernelKind::paper));
  auto s = random_density(grid37x23, 5);
  s[17] = -1e-3;
  EXPECT_THROW(solver.load_grid(s), InputError);
  s[17] = std::nan("");
  EXPECT_THROW(solver.load_grid(s), InputError);
  s.pop_back();
  EXPECT_THROW(solver.load_grid(s), InputError);
}

TEST(CartesianSolver, GridTooLargeForMemoryIsRefusedBeforeAllocating) {
  const CartesianGrid g = CartesianGrid::square(1 << 19, 1.0);
  try {
    CartesianSolver solver(g, options_for(KernelKind::paper));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs"), std::string::npos) << e.what();
  }
}

TEST(CartesianSolver, SinglePrecisionHoldsAboutHalfTheTransformMemory) {
  const CartesianGrid g = CartesianGrid::square(1024, 1.0);
  auto o = options_for(KernelKind::lattice, AccelMethod::kernel);
  const double f64 = static_cast<double>(cartesian_memory_bytes(g, o));
  o.precision = Precision::single_precision;
  const double f32 = static_cast<double>(cartesian_memory_bytes(g, o));
  // Transform buffers (two padded 4 n^2 grids, three n^2 kernel spectra) halve, 4 bytes saved per
  // value; Phi, gx, gy stay double and the kernel spectrum is made in double first (n^2 doubles).
  const double nn = 1024.0 * 1024.0;
  EXPECT_NEAR(f64 - f32, (2 * 4 * nn + 3 * nn) * 4 - 8 * nn, 0.02 * f64);
}

TEST(CartesianSolver, PrecisionOtherThanTheTypesIsALogicError) {
  auto o = options_for(KernelKind::paper);
  o.precision = Precision::single_precision;
  EXPECT_THROW(CartesianSolver(grid37x23, o), std::logic_error);
  EXPECT_THROW(parse_precision("half"), InputError);
}

TEST(CartesianSolver, InvalidGridIsRefused) {
  EXPECT_THROW(CartesianSolver(CartesianGrid{16, 16, 0, 0, -0.1, 0.1}, options_for(KernelKind::paper)),
               InputError);
  EXPECT_THROW(CartesianSolver(CartesianGrid{16, 16, 0, 0, 0.1, 0.1}, CartesianOptions{{KernelKind::softened, 0.0}}),
               InputError);
}

}  // namespace
}  // namespace diskgrav
