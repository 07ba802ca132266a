// Scenes: the compiled-in default, overlays, --set resolution and every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "diskgrav/error.hpp"
#include "diskgrav/sph/scene.hpp"

using namespace diskgrav;
using namespace diskgrav::sph;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

// The InputError message of f(), or "" if it does not throw one.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scene, DefaultIsThePapersDisk) {
  const Scene s = load_scene("", {});
  EXPECT_EQ(s.disk.mass, 0.5);
  EXPECT_EQ(s.disk.radius, 2.0);
  EXPECT_EQ(s.disk.central_mass, 0.5);
  EXPECT_EQ(s.disk.gamma, 1.667);
  EXPECT_EQ(s.disk.temperature, 0.01);
  EXPECT_EQ(s.rings.centres, (std::vector<double>{0.8, 1.2, 1.6}));
  EXPECT_EQ(s.gravity.solver_name(), "cartesian");
  EXPECT_EQ(s.particles.count, 160000);
}

TEST(Scene, FileAndSetOverrideInOrder) {
  const std::string path = write_temp("diskgrav_scene_test.toml", "name = \"t\"\n[particles]\ncount = 500\n[run]\nt_end = 3\n");
  const Scene s = load_scene(path, {"particles=700", "t_end=1", "gravity.solver=cylindrical", "run.outputs=[0.5]",
                                    "sph.alpha=2"});
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.particles.count, 700);
  EXPECT_EQ(s.run.t_end, 1.0);  // an integer where a float is expected
  EXPECT_EQ(s.gravity.solver_name(), "cylindrical");  // a bare word is a string
  EXPECT_EQ(s.run.outputs, std::vector<double>{0.5});
  EXPECT_EQ(s.sph.hydro.alpha, 2.0);
  // The merged text reproduces the scene.
  const Scene again = scene_from_text(s.text, {});
  EXPECT_EQ(again.particles.count, 700);
  EXPECT_EQ(again.gravity.solver_name(), "cylindrical");
  std::remove(path.c_str());
}

TEST(Scene, BadInputNamesTheKey) {
  EXPECT_NE(input_error([] { load_scene("", {"nonsense=1"}); }).find("unknown scene key 'nonsense'"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.nonsense=1"}); }).find("unknown"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"particles=many"}); }).find("wrong type"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.mass=-1"}); }).find("disk.mass"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"temperature=-0.1"}); }).find("disk.temperature"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.temperature_exponent=-1"}); }).find("disk.temperature_exponent"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.inner_taper=-0.1"}); }).find("disk.inner_taper"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.inner_taper=1.9"}); }).find("disk.inner_taper"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"sph.inner_boundary=-0.1"}); }).find("sph.inner_boundary"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"sph.inner_boundary=1.9"}); }).find("sph.inner_boundary"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"sph.outer_boundary=-0.1"}); }).find("sph.outer_boundary"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"sph.inner_boundary=0.9", "sph.outer_boundary=1.0"}); })
                .find("sph.outer_boundary"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"sph.boundary_spin=frozen"}); }).find("sph.boundary_spin"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"particles=0"}); }).find("particles.count"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"glass_steps=-1"}); }).find("particles.glass_steps"), std::string::npos);
  // The Cullen-Dehnen switch replaces Balsara's; both on is a contradiction, not a silent choice.
  EXPECT_NE(input_error([] { load_scene("", {"sph.cullen_dehnen=true"}); }).find("sph.balsara = false"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"glass_steps=10", "rings.balanced=false"}); }).find("rings.balanced"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"glass_steps=10", "wave.amplitude=0.01"}); }).find("wave.amplitude"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"disk.radius=3.99"}); }).find("larger than the gravity grid"),
            std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"gravity.solver=spectral"}); }).find("gravity.solver"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("", {"noequals"}); }).find("key=value"), std::string::npos);
  EXPECT_NE(input_error([] { load_scene("/nonexistent/scene.toml", {}); }).find("cannot open"), std::string::npos);
  const std::string bad = write_temp("diskgrav_scene_bad.toml", "[disk]\nmas = 1\n");
  EXPECT_NE(input_error([&] { load_scene(bad, {}); }).find("unknown scene key 'disk.mas'"), std::string::npos);
  const std::string broken = write_temp("diskgrav_scene_broken.toml", "[disk\n");
  EXPECT_NE(input_error([&] { load_scene(broken, {}); }).find("diskgrav_scene_broken.toml:1"), std::string::npos);
  std::remove(bad.c_str());
  std::remove(broken.c_str());
}

// The committed scenes and the grids the study scripts (scripts/sph-*) set: the factory's rounding
// (n = lround(2 half_width / cell), nr = lround(radius / hr), kept radius from the grid) gives the grid
// and the kept radius the scene derived before (half_width - cell; floor(radius / hr) hr - 2 hr), bit
// for bit, and the solver reports the same.
TEST(Scene, FactoryRoundingKeepsEveryCommittedGrid) {
  struct Case {
    const char* scene;
    std::vector<std::string> sets;
    double length, spacing;  // half_width and cell, or radius and hr
    int n;                   // cells across, or rings
  };
  const std::vector<Case> cases = {
      {"default", {}, 4.0, 0.016, 500},
      {"default", {"gravity.solver=cylindrical"}, 4.0, 0.02, 200},
      {"fig-cartesian-h008", {}, 4.0, 0.008, 1000},
      {"fig-cartesian-h016", {}, 4.0, 0.016, 500},
      {"fig-cylindrical", {}, 4.0, 0.02, 200},
      {"hot-disk", {}, 4.0, 0.05, 160},
      {"hot-disk", {"gravity.solver=cylindrical"}, 4.0, 0.05, 80},
      {"hot-disk", {"gravity.cell=0.025"}, 4.0, 0.025, 320},
      {"hot-disk", {"gravity.cell=0.016"}, 4.0, 0.016, 500},
      {"hot-disk", {"gravity.solver=cylindrical", "gravity.hr=0.02", "gravity.nphi=256"}, 4.0, 0.02, 200},
      {"wave", {}, 4.0, 0.016, 500},
      {"wave", {"gravity.cell=0.0625"}, 4.0, 0.0625, 128},
      {"wave", {"gravity.cell=0.125"}, 4.0, 0.125, 64},
      {"wave", {"gravity.cell=0.25"}, 4.0, 0.25, 32},
      {"fig-cartesian-h016", {"gravity.cell=0.032"}, 4.0, 0.032, 250},
      {"fig-cartesian-h016", {"gravity.cell=0.064", "gravity.half_width=4.032"}, 4.032, 0.064, 126},
      {"fig-cartesian-h016", {"gravity.cell=0.085", "gravity.half_width=4.08"}, 4.08, 0.085, 96},
  };
  for (const Case& c : cases) {
    std::vector<std::string> sets = c.sets;
    sets.push_back("gravity.threads=1");
    const Scene s = load_scene(std::string(DISKGRAV_SCENES) + "/" + c.scene + ".toml", sets);
    ASSERT_TRUE(s.gravity.solver) << c.scene;
    const SolverConfig& g = *s.gravity.solver;
    double old_kept = 0;
    if (g.kind == SolverKind::cartesian) {
      EXPECT_EQ(g.cartesian_grid.nx, c.n) << c.scene;
      EXPECT_EQ(g.cartesian_grid.ny, c.n) << c.scene;
      old_kept = c.length - c.spacing;
    } else {
      EXPECT_EQ(g.cylindrical_grid.nr, c.n) << c.scene;
      EXPECT_EQ(std::floor(c.length / c.spacing), c.n) << c.scene << ": floor and lround differ";
      old_kept = std::floor(c.length / c.spacing) * c.spacing - 2 * c.spacing;
    }
    EXPECT_EQ(g.kept_radius(), old_kept) << c.scene;
    EXPECT_EQ(s.kept_radius(), old_kept) << c.scene;
    EXPECT_EQ(make_solver(g)->kept_radius(), old_kept) << c.scene;
  }
}

// gravity.solver = "polar": the polar convolution solver on the cylinder's in-plane cells.
TEST(Scene, PolarSolverOnTheCylindersCells) {
  const Scene cyl = load_scene(std::string(DISKGRAV_SCENES) + "/hot-disk.toml",
                               {"gravity.solver=cylindrical", "gravity.threads=1"});
  const Scene polar = load_scene(std::string(DISKGRAV_SCENES) + "/hot-disk.toml",
                                 {"gravity.solver=polar", "gravity.threads=1"});
  ASSERT_TRUE(polar.gravity.solver);
  const SolverConfig& g = *polar.gravity.solver;
  EXPECT_EQ(g.kind, SolverKind::polar);
  EXPECT_EQ(polar.gravity.solver_name(), "polar");
  EXPECT_EQ(g.polar_grid.nr, cyl.gravity.solver->cylindrical_grid.nr);
  EXPECT_EQ(g.polar_grid.nphi, cyl.gravity.solver->cylindrical_grid.nphi);
  EXPECT_EQ(g.polar_grid.hr, cyl.gravity.solver->cylindrical_grid.hr);
  EXPECT_EQ(g.kept_radius(), cyl.gravity.solver->kept_radius());
}
