// Cloud-in-cell stencils: partition of unity, exactness on linear fields, the edge of the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "diskgrav/cloud_in_cell.hpp"

namespace diskgrav {
namespace {

const CartesianGrid g{10, 8, -1.0, -0.5, 0.2, 0.125};

TEST(CloudInCell, WeightsSumToOneAndReproduceLinearFields) {
  std::vector<double> f(g.cells());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) f[j * g.nx + i] = 3 * g.xc(i) - 2 * g.yc(j) + 0.5;
  for (auto [x, y] : {std::pair{-0.9, -0.4375}, {0.13, 0.2}, {0.9, 0.4375}, {0.0, 0.0}}) {
    const auto s = cic_stencil(g, x, y);
    ASSERT_TRUE(s) << x << "," << y;
    EXPECT_NEAR(s->w00() + s->w10() + s->w01() + s->w11(), 1.0, 1e-15);
    EXPECT_NEAR(s->interpolate(f.data(), g.nx), 3 * x - 2 * y + 0.5, 1e-13);
  }
}

TEST(CloudInCell, PointAtACellCentreTakesThatCell) {
  const auto s = cic_stencil(g, g.xc(4), g.yc(3));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->i, 4);
  EXPECT_EQ(s->j, 3);
  EXPECT_NEAR(s->w00(), 1.0, 1e-12);
}

TEST(CloudInCell, PointsWhoseCloudLeavesTheGridHaveNoStencil) {
  EXPECT_FALSE(cic_stencil(g, -0.95, 0.0));  // within half a cell of the left edge
  EXPECT_FALSE(cic_stencil(g, 0.0, 0.49));
  EXPECT_FALSE(cic_stencil(g, std::nan(""), 0.0));
  EXPECT_TRUE(cic_stencil(g, g.xc(g.nx - 1), g.yc(g.ny - 1)));
}

// The stencils are made on threads, but the error names the first bad particle, as a serial loop would.
TEST(CloudInCell, TheFirstBadParticleIsNamed) {
  std::vector<double> x(64, 0.1), y(64, 0.1), m(64, 1.0);
  x[40] = 5.0;   // outside
  m[50] = -1.0;  // negative mass
  std::vector<CicStencil> stencils;
  const auto message = [&] {
    try {
      particle_stencils(g, {x, y, m}, 3, stencils);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message().find("particle 40 "), std::string::npos) << message();
  m[30] = std::nan("");
  EXPECT_NE(message().find("particle 30 has mass"), std::string::npos) << message();
}

}  // namespace
}  // namespace diskgrav
