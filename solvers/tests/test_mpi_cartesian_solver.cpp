// Distributed Cartesian solver at the rank count it is started with: equal to the serial solver to
// 1e-12 (random and analytic densities, grids whose rows do not divide by the ranks, both transforms,
// both acceleration methods, the particle pair), the refusals: too many ranks, bad density on one
// rank only (every rank gets the same error, none hangs), and wisdom kept per rank count.
#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <tuple>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/mpi_cartesian_solver.hpp"
#include "diskgrav/mpi_session.hpp"
#include "mpi_test_util.hpp"
#include "serial_cic_deposit.hpp"

namespace diskgrav {
namespace {

constexpr double tolerance = 1e-12;

CartesianOptions options_for(KernelKind kind, AccelMethod accel) {
  CartesianOptions o;
  o.kernel = {kind, kind == KernelKind::softened ? 0.1 : 0.0};
  o.accel = accel;
  o.planner = Planner::estimate;
  o.threads = 1;
  return o;
}

// This rank's rows of a field on the whole grid.
std::span<const double> own_rows(const std::vector<double>& all, const MpiCartesianSolver& s) {
  return std::span<const double>(all).subspan(static_cast<std::size_t>(s.row_begin()) * s.grid().nx, s.cell_count());
}

void expect_equal_fields(const MpiCartesianSolver& d, const CartesianSolver& serial) {
  const std::vector<double> phi(serial.phi().begin(), serial.phi().end());
  const std::vector<double> gx(serial.accel(0).begin(), serial.accel(0).end());
  const std::vector<double> gy(serial.accel(1).begin(), serial.accel(1).end());
  EXPECT_LE(global_rel_diff(d.phi(), own_rows(phi, d)), tolerance);
  EXPECT_LE(global_rel_diff(d.accel(0), own_rows(gx, d)), tolerance);
  EXPECT_LE(global_rel_diff(d.accel(1), own_rows(gy, d)), tolerance);
}

using Case = std::tuple<MpiTransform, AccelMethod, KernelKind>;
class EveryTransform : public ::testing::TestWithParam<Case> {};

// 37 x 23 and 11 x 7 (prime row counts: no rank count above 1 divides them), hx != hy; 9 x 5 and
// 3 x 5, where FFTW's blocks leave a rank without rows (half, 4 ranks: 2, 2, 1, 0) or without spectral
// columns (3 ranks: 2, 2, 0 of the 4).
TEST_P(EveryTransform, RandomDensityEqualsSerial) {
  const auto [transform, accel, kernel] = GetParam();
  for (const CartesianGrid grid : {CartesianGrid{37, 23, -1.3, -0.7, 0.07, 0.045}, CartesianGrid{11, 7, 0.2, -0.4, 0.1, 0.13},
                                   CartesianGrid{9, 5, 0, 0, 0.1, 0.1}, CartesianGrid{3, 5, 0, 0, 0.2, 0.1}}) {
    const auto o = options_for(kernel, accel);
    CartesianSolver serial(grid, o);
    MpiCartesianSolver distributed(grid, o, MPI_COMM_WORLD, transform);
    const std::vector<double> sigma = uniform_values(grid.cells(), 11);
    serial.load_grid(sigma);
    distributed.load_grid(own_rows(sigma, distributed));
    EXPECT_NEAR(distributed.loaded_mass(), serial.loaded_mass(), 1e-12 * serial.loaded_mass());
    serial.solve();
    serial.solve_accelerations();
    distributed.solve();
    distributed.solve_accelerations();
    expect_equal_fields(distributed, serial);
  }
}

// An analytic disk through load_profile, twice through the same solver (plans reused).
TEST_P(EveryTransform, AnalyticDiskEqualsSerial) {
  const auto [transform, accel, kernel] = GetParam();
  const auto disk = make_disk("maclaurin");
  const CartesianGrid grid = CartesianGrid::square(30, disk->extent());
  const auto o = options_for(kernel, accel);
  CartesianSolver serial(grid, o);
  MpiCartesianSolver distributed(grid, o, MPI_COMM_WORLD, transform);
  for (int repeat = 0; repeat < 2; ++repeat) {
    serial.load_profile(*disk);
    distributed.load_profile(*disk);
    serial.solve();
    serial.solve_accelerations();
    distributed.solve();
    distributed.solve_accelerations();
    expect_equal_fields(distributed, serial);
  }
}

INSTANTIATE_TEST_SUITE_P(
    MpiCartesian, EveryTransform,
    ::testing::Combine(::testing::Values(MpiTransform::fftw_mpi, MpiTransform::half),
                       ::testing::Values(AccelMethod::finite_difference, AccelMethod::kernel),
                       ::testing::Values(KernelKind::lattice, KernelKind::integrated)),
    [](const auto& info) {
      std::string s = std::string(mpi_transform_name(std::get<0>(info.param))) + "_" +
                      std::string(accel_method_name(std::get<1>(info.param))) + "_" +
                      std::string(kernel_name(std::get<2>(info.param)));
      for (char& c : s)
        if (c == '-') c = '_';
      return s;
    });

// The same particles on every rank: each deposits into its own rows; interpolation sums every rank's
// share of each stencil, points across slab boundaries included.
TEST(MpiCartesian, ParticlesEqualSerial) {
  const CartesianGrid grid{19, 17, -1, -1, 2.0 / 19, 2.0 / 17};
  for (MpiTransform transform : {MpiTransform::fftw_mpi, MpiTransform::half}) {
    const auto o = options_for(KernelKind::lattice, AccelMethod::finite_difference);
    CartesianSolver serial(grid, o);
    MpiCartesianSolver distributed(grid, o, MPI_COMM_WORLD, transform);
    const std::size_t n = 400;
    const std::vector<double> u = uniform_values(3 * n, 5);
    std::vector<double> x(n), y(n), m(n);
    std::vector<Vec2> points(n);
    for (std::size_t p = 0; p < n; ++p) {
      x[p] = -0.9 + 1.8 * u[3 * p];
      y[p] = -0.9 + 1.8 * u[3 * p + 1];
      m[p] = 1e-3 * (0.5 + u[3 * p + 2]);
      points[p] = {x[p], y[p]};
    }
    const ParticleView particles{x, y, m};
    serial.deposit(particles);
    distributed.deposit(particles);
    EXPECT_NEAR(distributed.loaded_mass(), serial.loaded_mass(), 1e-12 * serial.loaded_mass());
    serial.solve();
    serial.solve_accelerations();
    distributed.solve();
    distributed.solve_accelerations();
    std::vector<double> phi_s(n), phi_d(n);
    std::vector<Vec2> g_s(n), g_d(n);
    serial.interpolate(points, phi_s, g_s);
    distributed.interpolate(points, phi_d, g_d);
    double dphi = 0, scale = 0, dg = 0, gscale = 0;
    for (std::size_t p = 0; p < n; ++p) {
      dphi = std::max(dphi, std::abs(phi_d[p] - phi_s[p]));
      scale = std::max(scale, std::abs(phi_s[p]));
      dg = std::max(dg, std::hypot(g_d[p].x - g_s[p].x, g_d[p].y - g_s[p].y));
      gscale = std::max(gscale, std::hypot(g_s[p].x, g_s[p].y));
    }
    EXPECT_LE(dphi / scale, tolerance);
    EXPECT_LE(dg / gscale, tolerance);
  }
}

// The deposit runs row by row on threads over this rank's rows (cloud_in_cell.hpp) but must add every
// cell's charges in particle order: Phi after it equals Phi after load_grid of the serial loop's
// deposit, every cell exactly, on 1 and 2 threads per rank and with both transforms.
TEST(MpiCartesian, ThreadedDepositIsTheSerialDepositBitForBit) {
  const CartesianGrid grid{29, 23, -1, -1, 2.0 / 29, 2.0 / 23};
  const std::size_t n = 3000;
  const std::vector<double> u = uniform_values(3 * n, 17);
  std::vector<double> x(n), y(n), m(n);
  for (std::size_t p = 0; p < n; ++p) {
    x[p] = grid.xc(0) + (grid.xc(grid.nx - 1) - grid.xc(0)) * u[3 * p];
    y[p] = grid.yc(0) + (grid.yc(grid.ny - 1) - grid.yc(0)) * u[3 * p + 1];
    m[p] = 0.1 + u[3 * p + 2];
  }
  const std::vector<double> serial = testing::serial_cic_deposit(grid, x, y, m);
  for (MpiTransform transform : {MpiTransform::fftw_mpi, MpiTransform::half}) {
    for (int threads : {1, 2}) {
      auto o = options_for(KernelKind::paper, AccelMethod::finite_difference);
      o.threads = threads;
      MpiCartesianSolver solver(grid, o, MPI_COMM_WORLD, transform);
      EXPECT_EQ(testing::cells_where_deposit_differs(solver, own_rows(serial, solver), {x, y, m}), 0u)
          << threads << " threads, " << mpi_transform_name(transform);
    }
  }
}

// A 3-row grid: fine up to 3 ranks, a clear InputError on every rank beyond.
TEST(MpiCartesian, MoreRanksThanRowsIsAnError) {
  const CartesianGrid grid{8, 3, 0, 0, 0.1, 0.1};
  const auto o = options_for(KernelKind::lattice, AccelMethod::finite_difference);
  const int ranks = mpi_size(MPI_COMM_WORLD);
  for (MpiTransform transform : {MpiTransform::fftw_mpi, MpiTransform::half}) {
    if (ranks > grid.ny) {
      try {
        MpiCartesianSolver s(grid, o, MPI_COMM_WORLD, transform);
        ADD_FAILURE() << "no error for " << ranks << " ranks on 3 rows";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("more than the 3 rows"), std::string::npos) << e.what();
      }
    } else {
      EXPECT_NO_THROW(MpiCartesianSolver(grid, o, MPI_COMM_WORLD, transform));
    }
  }
}

// A negative density in the last rank's rows only: every rank throws the same InputError.
TEST(MpiCartesian, BadDensityOnOneRankFailsEveryRank) {
  const CartesianGrid grid{9, 13, 0, 0, 0.1, 0.1};
  const auto o = options_for(KernelKind::lattice, AccelMethod::finite_difference);
  MpiCartesianSolver s(grid, o, MPI_COMM_WORLD, MpiTransform::half);
  std::vector<double> sigma(grid.cells(), 1.0);
  sigma.back() = -1;
  try {
    s.load_grid(own_rows(sigma, s));
    ADD_FAILURE() << "no error for a negative density";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(j=12, i=8)"), std::string::npos) << e.what();
  }
}

// Measured distributed plans leave their wisdom in the file of this rank count, "<wisdom>.mpi<K>", written
// by rank 0 from every rank's gathered wisdom.
TEST(MpiCartesian, WisdomIsKeptPerRankCount) {
  const CartesianGrid grid{12, 10, 0, 0, 0.1, 0.1};
  auto o = options_for(KernelKind::lattice, AccelMethod::finite_difference);
  o.planner = Planner::measure;
  const auto path = mpi_wisdom_path(MPI_COMM_WORLD);
  EXPECT_NE(path.string().find(".mpi" + std::to_string(mpi_size(MPI_COMM_WORLD))), std::string::npos);
  MpiCartesianSolver s(grid, o, MPI_COMM_WORLD, MpiTransform::half);
  int exists = mpi_rank(MPI_COMM_WORLD) == 0 && std::filesystem::exists(path);
  MPI_Bcast(&exists, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(exists) << path;
}

}  // namespace
}  // namespace diskgrav
