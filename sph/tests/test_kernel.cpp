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

// A disk with a few particles thrown far out with wide h (the hot disk's escaped rim): symmetric
// queries must still find every j with |r_ij| < h_j, in the order of the cells' indices (then of the
// particles' indices within a cell), which the bit-reproducible sums rely on, while the box they
// search cell by cell reaches no further than the disk's own h.
TEST(CellList, WideCellsListedApartKeepTheNeighboursAndTheirOrder) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), hu(0.02, 0.04);
  std::vector<double> x, y, h;
  while (x.size() < 4000) {
    const double a = u(rng), b = u(rng);
    if (a * a + b * b > 1) continue;
    x.push_back(a);
    y.push_back(b);
    h.push_back(hu(rng));
  }
  for (int k = 0; k < 6; ++k) {  // escaped: at r = 1.5-3, h up to 2.5, reaching well into the disk
    const double phi = 1.1 * k, r = 1.5 + 0.3 * k;
    x.push_back(r * std::cos(phi));
    y.push_back(r * std::sin(phi));
    h.push_back(1.0 + 0.3 * k);
  }
  const std::size_t n = x.size();
  CellList cells;
  cells.build(x, y, h, 0.03);
  ASSERT_LT(cells.symmetric_reach(), 0.05);
  const double x0 = *std::min_element(x.begin(), x.end()), y0 = *std::min_element(y.begin(), y.end());
  const int nx = static_cast<int>((*std::max_element(x.begin(), x.end()) - x0) / cells.cell()) + 1;
  const auto cell_of = [&](std::size_t j) {
    return static_cast<long>((y[j] - y0) / cells.cell()) * nx + static_cast<long>((x[j] - x0) / cells.cell());
  };
  std::vector<std::size_t> got;
  for (std::size_t i = 0; i < n; i += (i < 3990 ? 13 : 1)) {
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
