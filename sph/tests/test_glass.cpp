// The relaxed-glass start (glass.hpp): the jitter breaks the ring lattice, the damped relaxation brings
// the SPH sigma back to the disk's profile without moving mass across radii or out of the disk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "diskgrav/sph/glass.hpp"
#include "diskgrav/sph/scene.hpp"

namespace diskgrav::sph {

namespace {
const std::string hot_disk = std::string(DISKGRAV_SCENES) + "/hot-disk.toml";
}  // namespace

TEST(Glass, RelaxesTheJitteredLatticeToTheDisksProfile) {
  const Scene scene = load_scene(hot_disk, {});
  const DiskModel disk = DiskModel::from(scene);
  const double ra = scene.sph.accretion_radius, R = disk.radius;
  PlacementReport placed;
  Particles p = place_disk(disk, 3000, ra, scene.sph.hydro.eta, 1, placed);
  HydroParams params;
  params.eta = scene.sph.hydro.eta;
  const GlassReport g = relax_to_glass(p, disk, ra, params, 300, 7);
  std::printf("sigma_SPH / sigma_t - 1, rms: lattice %.4f, jittered %.4f, glass %.4f (%.0f %% moving)\n",
              g.rms_lattice, g.rms_jittered, g.rms_glass, 100 * g.moving_fraction);
  EXPECT_GT(g.moving_fraction, 0.8);
  EXPECT_GT(g.rms_jittered, 0.1);               // the jitter of up to half a spacing really disorders
  EXPECT_LT(g.rms_glass, 0.1 * g.rms_jittered);  // relaxed back to the profile ...
  EXPECT_LT(g.rms_glass, 0.01);                 // ... to within the lattice's own ~0.4 %
  // Mass stays at its radius: the placed fraction inside r = 1 against the Maclaurin disk's
  // M(< r) = M (1 - (1 - r^2 / R^2)^(3/2)), and no particle leaves [r_a, R].
  auto enclosed = [&](double r) { return 1 - std::pow(1 - r * r / (R * R), 1.5); };
  const double expected = (enclosed(1.0) - enclosed(ra)) / (1 - enclosed(ra));
  double inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    EXPECT_GE(r, ra);
    EXPECT_LE(r, R);
    inside += r < 1.0;
    EXPECT_EQ(p.vx[i], 0.0);
  }
  EXPECT_NEAR(inside / static_cast<double>(p.size()), expected, 0.005);
}

}  // namespace diskgrav::sph
