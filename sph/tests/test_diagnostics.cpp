// The flow profile of the diagnostics (FlowProfile: what carries angular momentum through each radial
// bin) on hand-placed particles, against values worked out by hand.
#include <gtest/gtest.h>

#include "diskgrav/sph/diagnostics.hpp"

using namespace diskgrav::sph;

// Bins of 0.2 on [0, 2]. Two particles in bin 5 (r = 1.05 on the x axis, r = 1.1 on the y axis), one
// beyond r_max and one at the origin, which no bin holds.
TEST(Diagnostics, FlowProfileOfHandPlacedParticles) {
  Particles p;
  p.resize(4);
  auto set = [&](std::size_t i, double m, double x, double y, double vx, double vy, double ax, double ay,
                 double pressure, double sigma) {
    p.m[i] = m, p.x[i] = x, p.y[i] = y, p.vx[i] = vx, p.vy[i] = vy, p.ax[i] = ax, p.ay[i] = ay;
    p.pressure[i] = pressure, p.sigma[i] = sigma;
  };
  set(0, 1, 1.05, 0, 0.1, 1.0, 0, 0.3, 0.02, 0.1);      // v_r = 0.1, v_phi = 1.0, torque 1.05 * 0.3
  set(1, 3, 0, 1.1, -1.2, -0.1, -0.5, 0, 0.015, 0.05);  // v_r = -0.1, v_phi = 1.2, torque 1.1 * 0.5
  set(2, 5, 2.5, 0, 0, 1, 1, 1, 1, 1);                  // beyond r_max
  set(3, 7, 0, 0, 1, 1, 1, 1, 1, 1);                    // at the origin
  const FlowProfile f = flow_profile(p, 2.0, 10);
  ASSERT_EQ(f.vphi.size(), 10u);
  const double tol = 1e-14;
  // Means over the masses 1 and 3: v_r = (0.1 - 0.3) / 4, v_phi = (1.0 + 3.6) / 4, T* = (0.2 + 0.9) / 4.
  EXPECT_NEAR(f.vr[5], -0.05, tol);
  EXPECT_NEAR(f.vphi[5], 1.15, tol);
  EXPECT_NEAR(f.temperature[5], 0.275, tol);
  // About the mean: (dv_r, dv_phi) = (0.15, -0.15) and (-0.05, 0.05).
  EXPECT_NEAR(f.dispersion[5], std::sqrt((0.045 + 3 * 0.005) / 4), tol);
  EXPECT_NEAR(f.reynolds[5], (-0.0225 - 3 * 0.0025) / 4, tol);
  EXPECT_NEAR(f.torque[5], 1.05 * 0.3 + 3 * 1.1 * 0.5, tol);
  for (int k = 0; k < 10; ++k) {
    if (k == 5) continue;
    for (const auto* v : {&f.vphi, &f.vr, &f.temperature, &f.dispersion, &f.reynolds, &f.torque})
      EXPECT_EQ((*v)[k], 0.0) << "bin " << k;
  }
}
