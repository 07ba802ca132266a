// The Wendland C2 kernel and the density pass: normalisation, derivatives against finite differences,
// sigma and Omega of a uniform lattice, and the cell list against a brute-force search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/sph/hydro.hpp"
#include "diskgrav/sph/kernel.hpp"
#include "diskgrav/sph/neighbours.hpp"

using namespace diskgrav::sph;

TEST(Kernel, WendlandC2IsNormalisedInTwoDimensions) {
  for (double H : {0.01, 0.3, 2.0}) {
    const int n = 20000;
    double sum = 0;
    for (int k = 0; k < n; ++k) {
      const double r = (k + 0.5) * H / n;
      sum += WendlandC2::w(r, H) * 2 * std::numbers::pi * r * H / n;
    }
    EXPECT_NEAR(sum, 1.0, 1e-8) << "H = " << H;
  }
}

TEST(Kernel, DerivativesMatchFiniteDifferences) {
  const double H = 0.7, e = 1e-6;
  for (double r : {0.05, 0.2, 0.4, 0.6, 0.69}) {
    const double dr = (WendlandC2::w(r + e, H) - WendlandC2::w(r - e, H)) / (2 * e);
    const double dh = (WendlandC2::w(r, H + e) - WendlandC2::w(r, H - e)) / (2 * e);
    EXPECT_NEAR(WendlandC2::dw_dr(r, H), dr, 1e-6 * std::abs(dr) + 1e-9);
    EXPECT_NEAR(WendlandC2::dw_dh(r, H), dh, 1e-6 * std::abs(dh) + 1e-9);
  }
  EXPECT_EQ(WendlandC2::w(H, H), 0.0);
  EXPECT_EQ(WendlandC2::dw_dr(1.5 * H, H), 0.0);
}

// A square lattice of spacing a and unit-density particles m = a^2: sigma = 1 to the kernel's
// discretisation error, h = eta a, and Omega = 1 up to the same error (sigma does not depend on h).
TEST(Density, UniformLatticeHasUnitSigmaAndUnitOmega) {
  const int n = 40;
  const double a = 1.0 / n;
  Particles p;
  p.resize(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * n + i;
      p.x[k] = (i + 0.5) * a;
      p.y[k] = (j + 0.5) * a;
      p.m[k] = a * a;
      p.h[k] = 2 * a;  // a poor first guess: Newton must move it
      p.id[k] = static_cast<std::int64_t>(k);
    }
  HydroParams hp;
  Hydro hydro(hp);
  const int iterations = hydro.density(p);
  EXPECT_LT(iterations, 40);
  const std::size_t centre = static_cast<std::size_t>(n / 2) * n + n / 2;
  EXPECT_NEAR(p.sigma[centre], 1.0, 0.01);
  EXPECT_NEAR(p.h[centre], hp.eta * a * std::sqrt(1 / p.sigma[centre]), 1e-8);
  EXPECT_NEAR(p.omega[centre], 1.0, 0.02);
  // The defining relation h = eta sqrt(m / sigma) holds at every particle, edges included.
  for (std::size_t k = 0; k < p.size(); ++k)
    ASSERT_NEAR(p.h[k], hp.eta * std::sqrt(p.m[k] / p.sigma[k]), 1e-8 * p.h[k]);
}

// A particle alone has only its own kernel: sigma = m W(0, h) and the target m eta^2 / h^2 fall alike
// with h, so no h solves it until h reaches other particles; 40 gathers of at most a factor 1.3 stop
// near h = 0.03 1.3^40 = 1100, short of the 5 x 5 patch 5000 away. The error names that particle.
TEST(Density, AnUnsolvableParticleIsNamed) {
  Particles p;
  p.resize(26);
  for (std::size_t k = 0; k < 26; ++k) {
    p.x[k] = k < 25 ? 0.01 * static_cast<double>(k % 5) : 5000.0;
    p.y[k] = k < 25 ? 0.01 * static_cast<double>(k / 5) : 700.0;
    p.m[k] = 1e-4;
    p.h[k] = 0.03;
    p.id[k] = static_cast<std::int64_t>(100 + k);
  }
  Hydro hydro{HydroParams{}};
  try {
    hydro.density(p);
    FAIL() << "no error";
  } catch (const diskgrav::SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 125 at (5000, 700)"), std::string::npos) << e.what();
  }
}

TEST(CellList, QueryEqualsBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), hu(0.01, 0.2);
  const std::size_t n = 3000;
  std::vector<double> x(n), y(n), h(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = u(rng);
    y[i] = 0.3 * u(rng);
    h[i] = hu(rng);
  }
  CellList cells;
  cells.build(x, y, h, 0.05);
  std::vector<std::size_t> got;
  for (std::size_t i = 0; i < n; i += 7) {
    for (bool symmetric : {false, true}) {
      got.clear();
      cells.query(x[i], y[i], h[i], symmetric, got);
      std::sort(got.begin(), got.end());
      std::vector<std::size_t> want;
      for (std::size_t j = 0; j < n; ++j) {
        const double d2 = (x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]);
        if (d2 < h[i] * h[i] || (symmetric && d2 < h[j] * h[j])) want.push_back(j);
      }
      ASSERT_EQ(got, want) << "particle " << i << " symmetric " << symmetric;
    }
  }
}

// Every symmetric query of particles i (every stride-th, and all from `all_from` on) returns the
// brute-force set of j with |r_ij| < max(h_i, h_j), in the order of the cells' indices (then of the
// particles' indices within a cell), which the bit-reproducible sums rely on.
namespace {

void expect_symmetric_queries_exact(const CellList& cells, const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& h, std::size_t stride, std::size_t all_from) {
  const std::size_t n = x.size();
  const double x0 = *std::min_element(x.begin(), x.end()), y0 = *std::min_element(y.begin(), y.end());
  const int nx = static_cast<int>((*std::max_element(x.begin(), x.end()) - x0) / cells.cell()) + 1;
  const auto cell_of = [&](std::size_t j) {
    return static_cast<long>((y[j] - y0) / cells.cell()) * nx + static_cast<long>((x[j] - x0) / cells.cell());
  };
  std::vector<std::size_t> got;
  for (std::size_t i = 0; i < n; i += (i < all_from ? stride : 1)) {
    got.clear();
    cells.query(x[i], y[i], h[i], true, got);
    std::vector<std::size_t> want;
    for (std::size_t j = 0; j < n; ++j) {
      const double d2 = (x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]);
      if (d2 < h[i] * h[i] || d2 < h[j] * h[j]) want.push_back(j);
    }
    std::stable_sort(want.begin(), want.end(), [&](std::size_t a, std::size_t b) { return cell_of(a) < cell_of(b); });
    ASSERT_EQ(got, want) << "particle " << i;
  }
}

// n particles in the unit disk with h in [h_disk, 2 h_disk), and `escaped` more thrown out: fewer than
// ten at r = 1.5-3 with h 1-2.5 (reaching well into the disk), or many in a sparse rim at r = 1.1-2 with
// h log-uniform from 0.02 to 0.24 (the hot disk's escaped rim at late times: most a little wider than
// the disk's, a tail of tens of times).
void disk_with_escaped(std::size_t n, double h_disk, int escaped, std::vector<double>& x, std::vector<double>& y,
                       std::vector<double>& h) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), hu(h_disk, 2 * h_disk);
  while (x.size() < n) {
    const double a = u(rng), b = u(rng);
    if (a * a + b * b > 1) continue;
    x.push_back(a);
    y.push_back(b);
    h.push_back(hu(rng));
  }
  for (int k = 0; k < escaped; ++k) {
    const double s = (k + 0.5) / escaped, phi = 1.1 * k;
    const double r = escaped < 10 ? 1.5 + 0.3 * k : 1.1 + 0.9 * s;
    x.push_back(r * std::cos(phi));
    y.push_back(r * std::sin(phi));
    h.push_back(escaped < 10 ? 1.0 + 0.3 * k : 0.02 * std::pow(12.0, s));
  }
}

}  // namespace

TEST(CellList, WideCellsListedApartKeepTheNeighboursAndTheirOrder) {
  std::vector<double> x, y, h;
  disk_with_escaped(4000, 0.02, 6, x, y, h);
  CellList cells;
  cells.build(x, y, h, 0.03);
  ASSERT_LT(cells.symmetric_reach(), 0.05);
  EXPECT_FALSE(cells.wide_cells_in_pyramid());  // six wide cells: a list
  expect_symmetric_queries_exact(cells, x, y, h, 13, 3990);
}

// Many escaped particles (500 in a sparse rim beside 20 000 in the disk): the cells set apart are found
// through the pyramid, and every query still returns the brute-force set in cell-index order.
TEST(CellList, ManyWideCellsFoundThroughThePyramidKeepTheNeighboursAndTheirOrder) {
  std::vector<double> x, y, h;
  disk_with_escaped(20000, 0.008, 500, x, y, h);
  CellList cells;
  cells.build(x, y, h, 0.012);
  ASSERT_LT(cells.symmetric_reach(), 0.02);  // the disk's h, not the rim's 0.24
  EXPECT_TRUE(cells.wide_cells_in_pyramid());
  expect_symmetric_queries_exact(cells, x, y, h, 37, 20000);
}
