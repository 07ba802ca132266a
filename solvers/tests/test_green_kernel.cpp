// Kernel values: the lattice self term, the closed-form and far-field cell means of 1/r and of the
// force kernel against independent quadrature, and kernel names.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "diskgrav/error.hpp"
#include "diskgrav/green_kernel.hpp"
#include "diskgrav/solver_factory.hpp"

namespace diskgrav {
namespace {

// Mean of f over [dx-hx/2, dx+hx/2] x [dy-hy/2, dy+hy/2] by 4-point Gauss-Legendre on m x m
// sub-cells (the integrand is smooth on the cell; the sub-cells keep the rule far from the origin).
template <class F>
double cell_mean(F f, double dx, double dy, double hx, double hy, int m) {
  static constexpr double node[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                     0.8611363115940526};
  static constexpr double weight[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                       0.3478548451374538};
  const double sx = hx / m, sy = hy / m;
  double s = 0;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const double cx = dx - hx / 2 + (a + 0.5) * sx, cy = dy - hy / 2 + (b + 0.5) * sy;
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q)
          s += weight[p] * weight[q] * f(cx + 0.5 * sx * node[p], cy + 0.5 * sy * node[q]);
    }
  return s / (4.0 * m * m);
}

TEST(LatticeSelfTerm, SquareCellsMatchTheKnownConstant) {
  EXPECT_NEAR(lattice_self_term(1.0, 1.0), 3.900264920, 1e-9);
  EXPECT_NEAR(lattice_self_term(0.01, 0.01) * 0.01, 3.900264920, 1e-9);
}

TEST(LatticeSelfTerm, RectangularCellsMatchAndAreSymmetric) {
  EXPECT_NEAR(lattice_self_term(1.0, 2.0), 2.5213, 1e-4);
  EXPECT_DOUBLE_EQ(lattice_self_term(1.0, 2.0), lattice_self_term(2.0, 1.0));
}

TEST(MeanInverseDistance, SelfCellIsTheRectangleIntegral) {
  // (a asinh(b/a) + b asinh(a/b)) / (a b) with a = hx/2, b = hy/2; for a square 4 asinh(1) / h.
  EXPECT_NEAR(mean_inverse_distance(0, 0, 1.0, 1.0), 4 * std::asinh(1.0), 1e-14);
  const double a = 0.35, b = 0.2;
  EXPECT_NEAR(mean_inverse_distance(0, 0, 2 * a, 2 * b), (a * std::asinh(b / a) + b * std::asinh(a / b)) / (a * b),
              1e-13);
}

TEST(MeanInverseDistance, MatchesQuadratureNearAndFar) {
  auto inv_r = [](double x, double y) { return 1 / std::hypot(x, y); };
  for (auto [i, j] : {std::pair{1, 0}, {2, 3}, {10, -7}, {47, 5}, {60, 30}, {200, -3}}) {
    const double hx = 0.7, hy = 0.45, dx = i * hx, dy = j * hy;
    const double quad = cell_mean(inv_r, dx, dy, hx, hy, 24);
    EXPECT_NEAR(mean_inverse_distance(dx, dy, hx, hy) / quad, 1.0, 1e-12) << i << "," << j;
  }
}

TEST(MeanInverseDistance, ContinuousAcrossTheFarFieldSwitch) {
  // The closed form holds inside 48 cells, the series outside: both sides agree to round-off.
  const double h = 1.0;
  for (double r : {47.9, 48.0, 48.1}) {
    const double closed_side = mean_inverse_distance(r - 0.2, 0, h, h);
    // On the x axis the mean is 1/r + (h^2/24)(u_xx + u_yy) = (1/r)(1 + h^2 / (24 r^2)).
    EXPECT_NEAR(closed_side * (r - 0.2), 1.0 + (1.0 / 24) / ((r - 0.2) * (r - 0.2)), 1e-8);
  }
  const double in = mean_inverse_distance(47.99, 0.3, h, h), out = mean_inverse_distance(48.01, 0.3, h, h);
  EXPECT_NEAR(in / out, 48.01 / 47.99, 1e-7);
}

TEST(MeanForceKernel, MatchesQuadratureNearAndFar) {
  auto dx_kernel = [](double x, double y) { return x / std::pow(std::hypot(x, y), 3); };
  auto dy_kernel = [](double x, double y) { return y / std::pow(std::hypot(x, y), 3); };
  for (auto [i, j] : {std::pair{1, 1}, {3, -2}, {12, 9}, {31, 4}, {40, -20}, {150, 80}}) {
    const double hx = 0.3, hy = 0.5, dx = i * hx, dy = j * hy;
    const Vec2 d = mean_force_kernel(dx, dy, hx, hy);
    EXPECT_NEAR(d.x / cell_mean(dx_kernel, dx, dy, hx, hy, 24), 1.0, 1e-11) << i << "," << j;
    EXPECT_NEAR(d.y / cell_mean(dy_kernel, dx, dy, hx, hy, 24), 1.0, 1e-11) << i << "," << j;
  }
}

TEST(MeanForceKernel, IsMinusTheGradientOfTheMeanPotential) {
  const double hx = 0.4, hy = 0.25, e = 1e-5;
  for (auto [dx, dy] : {std::pair{0.8, 0.5}, {-1.2, 2.0}, {3.0, -0.25}}) {
    const Vec2 d = mean_force_kernel(dx, dy, hx, hy);
    const double ddx = -(mean_inverse_distance(dx + e, dy, hx, hy) - mean_inverse_distance(dx - e, dy, hx, hy)) / (2 * e);
    const double ddy = -(mean_inverse_distance(dx, dy + e, hx, hy) - mean_inverse_distance(dx, dy - e, hx, hy)) / (2 * e);
    EXPECT_NEAR(d.x, ddx, 1e-7 * std::abs(ddx) + 1e-9);
    EXPECT_NEAR(d.y, ddy, 1e-7 * std::abs(ddy) + 1e-9);
  }
}

TEST(GreenKernel, SelfTermsFollowTheirDefinitions) {
  const double hx = 0.02, hy = 0.03;
  EXPECT_DOUBLE_EQ(GreenKernel({KernelKind::paper}, hx, hy).potential(0, 0), 1 / (0.5 * hx));
  EXPECT_DOUBLE_EQ(GreenKernel({KernelKind::lattice}, hx, hy).potential(0, 0), lattice_self_term(hx, hy));
  EXPECT_DOUBLE_EQ(GreenKernel({KernelKind::cell_average}, hx, hy).potential(0, 0),
                   mean_inverse_distance(0, 0, hx, hy));
  EXPECT_DOUBLE_EQ(GreenKernel({KernelKind::cell_average}, hx, hy).potential(2, 1), 1 / std::hypot(2 * hx, hy));
  EXPECT_DOUBLE_EQ(GreenKernel({KernelKind::softened, 0.05}, hx, hy).potential(0, 0), 20.0);
  EXPECT_EQ(GreenKernel({KernelKind::paper}, hx, hy).force(0, 0).x, 0.0);
}

TEST(GreenKernel, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const auto& n : kernel_names()) EXPECT_EQ(kernel_name(parse_kernel(n, 0.1).kind), n);
  EXPECT_THROW(parse_kernel("gaussian"), InputError);
  EXPECT_THROW(parse_kernel("softened", 0.0), InputError);
  EXPECT_EQ(kernel_sampling(KernelKind::integrated), Sampling::cell_average);
  EXPECT_EQ(kernel_sampling(KernelKind::lattice), Sampling::point);
}

}  // namespace
}  // namespace diskgrav
