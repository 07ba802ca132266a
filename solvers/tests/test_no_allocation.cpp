// The second and later solves allocate no heap memory: malloc and friends are interposed in this test
// executable (glibc resolves the library's and FFTW's calls to them here too) and counted while armed.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);

namespace {
std::atomic<bool> armed{false};
std::atomic<long> allocations{0};
void count() {
  if (armed.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
// The heap allocations made while f runs.
template <class F>
long allocations_during(F&& f) {
  allocations = 0;
  armed = true;
  f();
  armed = false;
  return allocations.load();
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  count();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count();
  *out = __libc_memalign(align, n);
  return *out ? 0 : 12;
}
void* memalign(std::size_t align, std::size_t n) {  // what fftw_malloc calls
  count();
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
}

namespace diskgrav {
namespace {

class Solves : public ::testing::TestWithParam<AccelMethod> {};

TEST_P(Solves, SecondAndLaterSolvesAllocateNothing) {
  const CartesianGrid g = CartesianGrid::square(64, 1.0);
  CartesianOptions o;
  o.planner = Planner::estimate;
  o.accel = GetParam();
  o.threads = 2;
  CartesianSolver solver(g, o);
  std::vector<double> sigma(g.cells());
  for (std::size_t c = 0; c < sigma.size(); ++c) sigma[c] = 1.0 + std::sin(0.1 * c);
  const double x[] = {0.1, -0.2}, y[] = {0.3, 0.05}, m[] = {0.5, 0.25};
  // Warm-up: thread pools and lazily created state exist after the first solve; the first deposit sizes
  // its stencil and row buffers.
  solver.deposit({x, y, m});
  solver.load_grid(sigma);
  solver.solve();
  solver.solve_accelerations();

  EXPECT_EQ(allocations_during([&] {
              for (int rep = 0; rep < 3; ++rep) {
                solver.load_grid(sigma);
                solver.solve();
                solver.solve_accelerations();
                solver.deposit({x, y, m});
                solver.solve();
                solver.solve_accelerations();
              }
            }),
            0);
}

// The counter itself works, also for allocations made inside FFTW (so the test above can fail).
TEST(Solves, CounterSeesAnAllocation) {
  void* volatile p = nullptr;
  void* volatile q = nullptr;
  EXPECT_EQ(allocations_during([&] {
              p = std::malloc(100);
              q = fftw_malloc(100);
            }),
            2);
  std::free(p);
  fftw_free(q);
}

// The cylindrical solver in the modes SPH runs use: tolerance (warm), fixed budget, and a deposit.
TEST(Solves, CylindricalSorSolvesAllocateNothing) {
  const CylindricalGrid g{24, 32, 1.0 / 24};
  CylindricalOptions o;
  o.planner = Planner::estimate;
  o.threads = 2;
  o.nz = 24;
  o.control.tol = 1e-6;
  CylindricalSolver solver(g, o);
  std::vector<double> sigma(g.cells());
  for (int k = 0; k < g.nphi; ++k)
    for (int i = 0; i < g.nr; ++i) {
      const double r = g.rc(i);
      sigma[k * g.nr + i] = r < 0.7 ? (1 - r / 0.7) * (1 + 0.2 * std::cos(2 * g.phic(k))) : 0.0;
    }
  const double x[] = {0.1, -0.2}, y[] = {0.3, 0.05}, m[] = {0.5, 0.25};
  solver.deposit({x, y, m});  // the first deposit sizes its stencil and ring buffers
  solver.load_grid(sigma);
  solver.solve();
  solver.solve_accelerations();
  SolveControl budget = o.control;
  budget.budget = 5;

  EXPECT_EQ(allocations_during([&] {
              for (int rep = 0; rep < 2; ++rep) {
                solver.load_grid(sigma);
                solver.solve();
                solver.solve_accelerations();
                solver.deposit({x, y, m});
                solver.set_control(budget);
                solver.solve();
                solver.solve_accelerations();
                solver.set_control(o.control);
              }
            }),
            0);
}

INSTANTIATE_TEST_SUITE_P(Accel, Solves, ::testing::Values(AccelMethod::finite_difference, AccelMethod::kernel),
                         [](const auto& info) { return info.param == AccelMethod::kernel ? "kernel" : "fd"; });

}  // namespace
}  // namespace diskgrav
