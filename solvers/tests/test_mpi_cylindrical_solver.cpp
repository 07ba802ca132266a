// Cylindrical solver with its harmonics over the ranks it is started with: equal to the serial solver
// to 1e-12 (SOR to a tolerance, warm-started again after a change, and the direct method; random and
// analytic densities; harmonic counts that do not divide by the ranks), each rank holding only its
// harmonics' solutions, and a clear error for more ranks than harmonics.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/mpi_harmonic_exchange.hpp"
#include "diskgrav/mpi_session.hpp"
#include "mpi_test_util.hpp"

namespace diskgrav {
namespace {

constexpr double tolerance = 1e-12;

CylindricalOptions options_for(SolveMethod method) {
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.threads = 1;
  o.control.method = method;
  o.control.tol = 1e-10;
  return o;
}

CylindricalOptions distributed(CylindricalOptions o) {
  o.exchange = std::make_shared<MpiHarmonicExchange>(MPI_COMM_WORLD);
  return o;
}

void expect_equal(CylindricalSolver& d, CylindricalSolver& serial) {
  serial.solve();
  serial.solve_accelerations();
  d.solve();
  d.solve_accelerations();
  EXPECT_LE(global_rel_diff(d.phi(), serial.phi()), tolerance);
  EXPECT_LE(global_rel_diff(d.accel(0), serial.accel(0)), tolerance);
  EXPECT_LE(global_rel_diff(d.accel(1), serial.accel(1)), tolerance);
  EXPECT_EQ(d.report().iterations, serial.report().iterations);
  for (int m = 0; m < serial.harmonic_count(); ++m)
    EXPECT_EQ(d.harmonic_status(m).iterations, serial.harmonic_status(m).iterations) << "m = " << m;
}

class EveryMethod : public ::testing::TestWithParam<SolveMethod> {};

// nphi = 14: 8 harmonics, which 3 ranks cannot share evenly; then a warm start after a change.
TEST_P(EveryMethod, RandomDensityEqualsSerial) {
  const CylindricalGrid grid{13, 14, 0.1};
  const auto o = options_for(GetParam());
  CylindricalSolver serial(grid, o), d(grid, distributed(o));
  std::vector<double> sigma = uniform_values(grid.cells(), 3);
  for (std::size_t c = 0; c < sigma.size(); ++c)
    if (static_cast<int>(c % grid.nr) >= grid.nr / 2) sigma[c] = 0;  // the multipole boundary wants an empty rim
  serial.load_grid(sigma);
  d.load_grid(sigma);
  expect_equal(d, serial);
  for (double& s : sigma) s *= 1.01;
  serial.load_grid(sigma);
  d.load_grid(sigma);
  expect_equal(d, serial);
}

TEST_P(EveryMethod, AnalyticDiskEqualsSerial) {
  const auto disk = make_disk("maclaurin");
  const CylindricalGrid grid{20, 22, 2 * disk->support_radius() / 20};
  const auto o = options_for(GetParam());
  CylindricalSolver serial(grid, o), d(grid, distributed(o));
  serial.load_profile(*disk);
  d.load_profile(*disk);
  expect_equal(d, serial);
}

INSTANTIATE_TEST_SUITE_P(MpiCylindrical, EveryMethod, ::testing::Values(SolveMethod::sor, SolveMethod::direct),
                         [](const auto& info) { return std::string(solve_method_name(info.param)); });

// Each rank owns at most ceil(harmonics / ranks); m = 0, the costliest, on rank 0; every harmonic owned.
TEST(MpiCylindrical, HarmonicsAreSharedOut) {
  const CylindricalGrid grid{13, 14, 0.1};
  CylindricalSolver d(grid, distributed(options_for(SolveMethod::sor)));
  const int ranks = mpi_size(MPI_COMM_WORLD), n = d.harmonic_count();
  std::vector<int> count(ranks, 0);
  for (int m = 0; m < n; ++m) ++count[d.harmonic_owner(m)];
  for (int r = 0; r < ranks; ++r) EXPECT_LE(count[r], (n + ranks - 1) / ranks);
  EXPECT_EQ(d.harmonic_owner(0), 0);
  const int rank = mpi_rank(MPI_COMM_WORLD);
  int other = -1;
  for (int m = 0; m < n && other < 0; ++m)
    if (d.harmonic_owner(m) != rank) other = m;
  if (other >= 0) EXPECT_THROW(d.solve_harmonic(other), InputError);
}

// nphi = 4 has 3 harmonics: a fourth rank gets a clear error on every rank.
TEST(MpiCylindrical, MoreRanksThanHarmonicsIsAnError) {
  const CylindricalGrid grid{8, 4, 0.1};
  const int ranks = mpi_size(MPI_COMM_WORLD);
  if (ranks > 3) {
    try {
      CylindricalSolver d(grid, distributed(options_for(SolveMethod::sor)));
      ADD_FAILURE() << "no error for " << ranks << " ranks on 3 harmonics";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("more than the 3 angular harmonics"), std::string::npos) << e.what();
    }
  } else {
    EXPECT_NO_THROW(CylindricalSolver(grid, distributed(options_for(SolveMethod::sor))));
  }
}

}  // namespace
}  // namespace diskgrav
