// Per kernel and disk: an absolute error bound at one resolution and the observed order of convergence
// between two resolutions, against the exact potential (as the Athena++ gravity regression tests do).
// Bounds and orders are data: validation/tests/kernel_orders.tsv.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "diskgrav/accuracy.hpp"
#include "diskgrav/solver_factory.hpp"

#ifndef DISKGRAV_TEST_DATA
#error "DISKGRAV_TEST_DATA must name the folder of kernel_orders.tsv"
#endif

namespace diskgrav {
namespace {

struct Expectation {
  std::string disk, kernel, accel;
  int n_coarse, n_fine;
  double max_phi_l2, min_order_phi, max_g_p90, min_order_g;
};

std::vector<Expectation> expectations() {
  std::ifstream in(std::string(DISKGRAV_TEST_DATA) + "/kernel_orders.tsv");
  std::vector<Expectation> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Expectation e;
    s >> e.disk >> e.kernel >> e.accel >> e.n_coarse >> e.n_fine >> e.max_phi_l2 >> e.min_order_phi >> e.max_g_p90 >>
        e.min_order_g;
    if (s) out.push_back(e);
  }
  return out;
}

// Test names carry the case; keep gtest's parameter printout to the same words.
void PrintTo(const Expectation& e, std::ostream* os) { *os << e.disk << " " << e.kernel << " " << e.accel; }

ErrorStats errors_at(const Expectation& e, int n) {
  const auto disk = make_disk(e.disk);
  const CartesianGrid grid = CartesianGrid::square(n, disk->extent());
  const KernelSpec kernel = parse_kernel(e.kernel, 0.02);
  CartesianSolver solver(grid, {kernel, parse_accel(e.accel), 0, Planner::estimate});
  const Reference plain = reference_on(*disk, grid);
  const Reference ref = kernel.kind == KernelKind::softened ? reference_on(*disk, grid, kernel.softening) : plain;
  solver.load_grid(solver.sampling() == Sampling::point ? plain.sigma_point : plain.sigma_average);
  solver.solve();
  solver.solve_accelerations();
  return measure_errors(solver.phi(), solver.accel(0), solver.accel(1), ref);
}

class KernelOrder : public ::testing::TestWithParam<Expectation> {};

TEST_P(KernelOrder, ErrorBoundAndObservedOrder) {
  const Expectation& e = GetParam();
  const ErrorStats coarse = errors_at(e, e.n_coarse), fine = errors_at(e, e.n_fine);
  const double ratio = std::log2(double(e.n_fine) / e.n_coarse);
  const double order_phi = std::log2(coarse.phi_l2 / fine.phi_l2) / ratio;
  const double order_g = std::log2(coarse.g_p90 / fine.g_p90) / ratio;
  RecordProperty("phi_l2", std::to_string(fine.phi_l2));
  RecordProperty("order_phi", std::to_string(order_phi));
  EXPECT_LE(fine.phi_l2, e.max_phi_l2);
  EXPECT_GE(order_phi, e.min_order_phi) << "Phi L2 " << coarse.phi_l2 << " -> " << fine.phi_l2;
  EXPECT_LE(fine.g_p90, e.max_g_p90);
  EXPECT_GE(order_g, e.min_order_g) << "g p90 " << coarse.g_p90 << " -> " << fine.g_p90;
}

INSTANTIATE_TEST_SUITE_P(Disks, KernelOrder, ::testing::ValuesIn(expectations()), [](const auto& info) {
  std::string n = info.param.disk + "_" + info.param.kernel + "_" + info.param.accel;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

}  // namespace
}  // namespace diskgrav
