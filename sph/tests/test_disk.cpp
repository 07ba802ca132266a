// The whole run on small disks: a hot Maclaurin disk (no rings) keeps sigma(r) and conserves angular
// momentum on each grid over a capped time; total mass is exactly accounted for; a restart from a
// snapshot continues bit for bit (Cartesian, cylindrical with its SOR warm state, the Cullen-Dehnen
// switch's state and the inner boundary's radii); that switch stays low in the disk's shear; the inner
// boundary keeps its particles on their circles, conserves angular momentum and holds the hot disk
// outside it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "diskgrav/sph/initial_conditions.hpp"
#include "diskgrav/sph/boundary_rings.hpp"
#include "diskgrav/sph/simulation.hpp"

using namespace diskgrav::sph;

namespace {

const std::string hot_disk = std::string(DISKGRAV_SCENES) + "/hot-disk.toml";

std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("diskgrav_sph_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

nlohmann::json read_series(const std::filesystem::path& dir) {
  std::ifstream in(dir / "diagnostics.json");
  return nlohmann::json::parse(in);
}

// sigma(r) in 0.1-wide bins over [lo, 1.6] at the first and last record; the largest relative change.
// (Inside 0.5 the disk drains into the accretion radius, a numerical transport that shrinks with the
// particle spacing, results/sph/hot-disk/README.md; outside 1.6 the free rim spreads.)
double profile_change(const nlohmann::json& series, double lo_edge = 0.5) {
  const auto& first = series["records"].front()["sigma_r"];
  const auto& last = series["records"].back()["sigma_r"];
  const std::vector<double> r = series["axes"]["r"];
  double worst = 0;
  for (double lo = lo_edge; lo < 1.6 - 1e-9; lo += 0.1) {
    double a = 0, b = 0, area = 0;
    for (std::size_t k = 0; k < r.size(); ++k)
      if (r[k] >= lo && r[k] < lo + 0.1) {
        a += first[k].get<double>() * r[k];
        b += last[k].get<double>() * r[k];
        area += r[k];
      }
    worst = std::max(worst, std::abs(b - a) / a);
  }
  return worst;
}

void hot_disk_stays(const std::vector<std::string>& sets, const std::string& label) {
  const auto dir = temp_dir(label);
  Simulation sim(load_scene(hot_disk, sets));
  sim.initialise();
  ASSERT_EQ(sim.run(dir, false), RunStatus::finished) << sim.message();
  const nlohmann::json s = read_series(dir);
  const auto& last = s["records"].back();
  const double change = profile_change(s);
  const double dl = last["drift"]["angular_momentum"], de = last["drift"]["energy"];
  std::printf("%s: t = %.2f, %lld steps: max |d sigma / sigma| over r in [0.5, 1.6] = %.4f, "
              "|dL/L| = %.2e, |dE/E| = %.2e, lost %lld, accreted %lld\n",
              label.c_str(), last["time"].get<double>(), last["step"].get<long long>(), change, dl, de,
              last["lost"]["count"].get<long long>(), last["accreted"]["count"].get<long long>());
  EXPECT_LT(change, 0.05);
  // Angular momentum about the origin: exact in the SPH forces (pairwise central), changed by the
  // grid's torques (the cylinder's finite SOR budget adds its own) and the leapfrog's O(dt^2) error;
  // measured 5e-7 (Cartesian) and 2e-5 (cylindrical, budget 2) at t = 1.
  EXPECT_LT(dl, 1e-4);
  EXPECT_LT(de, 5e-3);
  // Mass is exactly accounted for: particles + accreted + lost = the initial particle mass.
  const double total = last["mass"]["total"], initial = s["records"].front()["mass"]["total"];
  EXPECT_NEAR(total, initial, 1e-13);
  std::filesystem::remove_all(dir);
}

// Straight run to t_end = 0.1 against a run restarted from the snapshot at t = 0.05: every particle
// array of the final snapshots is identical.
void restart_is_exact(const std::vector<std::string>& extra, const std::string& label) {
  std::vector<std::string> sets{"particles=1500", "t_end=0.1", "run.outputs=[0.05]"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const auto a = temp_dir(label + "_straight"), b = temp_dir(label + "_restart");
  {
    Simulation sim(load_scene(hot_disk, sets));
    sim.initialise();
    ASSERT_EQ(sim.run(a, false), RunStatus::finished);
    ASSERT_GT(sim.state().step, 4);
  }
  {
    std::filesystem::create_directories(b);
    std::filesystem::copy_file(a / "snapshot_0001.h5", b / "snapshot_0001.h5");
    const Snapshot snap = read_snapshot(b / "snapshot_0001.h5");
    ASSERT_EQ(snap.state.time, 0.05);
    Simulation sim(scene_from_text(snap.scene_text, {}));
    sim.restore(snap);
    ASSERT_EQ(sim.run(b, false), RunStatus::finished);
  }
  const Snapshot x = read_snapshot(a / "snapshot_0002.h5"), y = read_snapshot(b / "snapshot_0002.h5");
  EXPECT_EQ(x.state.step, y.state.step);
  EXPECT_EQ(x.state.time, y.state.time);
  for (const Particles::Field& f : Particles::fields())
    EXPECT_EQ(x.particles.*f.member, y.particles.*f.member) << label << ": " << f.name;
  EXPECT_EQ(x.particles.id, y.particles.id);
  EXPECT_EQ(x.warm_state, y.warm_state);
  EXPECT_EQ(x.state.gravity_iterations, y.state.gravity_iterations);
  EXPECT_EQ(x.state.boundary_lz, y.state.boundary_lz);
  EXPECT_EQ(x.state.boundary_energy, y.state.boundary_energy);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

}  // namespace

// Capped at t = 1 (an inner orbit at r = 0.5 takes ~2.5; the outer edge ~15): under 30 s on 2 cores.
TEST(HotDisk, CartesianKeepsProfileAndAngularMomentum) { hot_disk_stays({"t_end=1", "run.outputs=[0.5]"}, "hot-disk cartesian"); }

TEST(HotDisk, CylindricalKeepsProfileAndAngularMomentum) {
  hot_disk_stays({"t_end=1", "run.outputs=[0.5]", "gravity.solver=cylindrical"}, "hot-disk cylindrical");
}

// Diagnostics-only records in between must not touch the state.
TEST(Restart, CartesianContinuesBitForBit) { restart_is_exact({"diagnostics.every=0.03"}, "cartesian"); }

// Steps of exactly run.dt_max = 0.005 sum to a rounding error short of 0.05, 0.06 and 0.07 (at steps
// 10, 12 and 14); each multiple of diagnostics.every still gets its record, and none twice.
TEST(Diagnostics, EveryMultipleOfTheIntervalGetsARecord) {
  const auto dir = temp_dir("every");
  Simulation sim(load_scene(hot_disk, {"particles=1500", "t_end=0.1", "run.outputs=[]", "run.dt_max=0.005",
                                       "diagnostics.every=0.01"}));
  sim.initialise();
  ASSERT_EQ(sim.run(dir, false), RunStatus::finished) << sim.message();
  const nlohmann::json s = read_series(dir);
  ASSERT_EQ(s["records"].back()["step"].get<int>(), 20) << "the steps must all be dt_max for this test";
  std::vector<double> times;
  for (const auto& r : s["records"]) times.push_back(r["time"]);
  ASSERT_EQ(times.size(), 11u);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], 0.01 * k, 1e-12) << "record " << k;
  std::filesystem::remove_all(dir);
}

// The switch's state (each alpha and the previous div v) is in the snapshot.
TEST(Restart, CullenDehnenContinuesBitForBit) {
  restart_is_exact({"sph.balsara=false", "sph.cullen_dehnen=true"}, "cullen_dehnen");
}

TEST(Restart, CylindricalWarmStartContinuesBitForBit) {
  restart_is_exact({"gravity.solver=cylindrical", "gravity.budget=1"}, "cylindrical");
}

// The held radii are a per-particle snapshot field.
TEST(Restart, BoundaryRingsContinueBitForBit) {
  restart_is_exact({"sph.inner_boundary=0.15", "sph.outer_boundary=0.2"}, "boundary_rings");
}

// The fixed spin's tally and the last force pass's load are in the snapshot's state.
TEST(Restart, FixedSpinRingsContinueBitForBit) {
  restart_is_exact({"sph.inner_boundary=0.15", "sph.outer_boundary=0.2", "sph.boundary_spin=fixed"}, "fixed_spin");
}

// Held particles (sph.inner_boundary = 0.15 and sph.outer_boundary = 0.2: those placed inside r = 0.25
// and beyond r = 1.8) stay on their circles through the kicks and the drift, radius exact to rounding and
// no radial velocity, while the tangential forces turn them (their angular momentum changes) and the
// free particles next to them move in r.
TEST(BoundaryRings, HeldParticlesStayOnTheirCircles) {
  Simulation sim(load_scene(hot_disk, {"particles=1500", "sph.inner_boundary=0.15", "sph.outer_boundary=0.2",
                                       "disk.temperature_exponent=2"}));
  sim.initialise();
  const Particles p0 = sim.particles();
  const std::int64_t inner = sim.initial_report()["inner_boundary_held"];
  const std::int64_t outer = sim.initial_report()["outer_boundary_held"];
  ASSERT_GT(inner, 10);
  ASSERT_GT(outer, 10);
  while (sim.state().time < 0.3) sim.step(1.0);
  const Particles& p = sim.particles();
  std::int64_t still_held = 0;
  double free_moved_inner = 0, free_moved_outer = 0, turned = 0;
  for (std::size_t i = 0, j = 0; i < p.size(); ++i) {
    while (p0.id[j] != p.id[i]) ++j;  // removal keeps the order
    const double r = std::hypot(p.x[i], p.y[i]), r0 = std::hypot(p0.x[j], p0.y[j]);
    if (!is_held(p, i)) {
      if (r0 < 0.35) free_moved_inner = std::max(free_moved_inner, std::abs(r - r0));
      if (r0 > 1.7) free_moved_outer = std::max(free_moved_outer, std::abs(r - r0));
      continue;
    }
    ++still_held;
    EXPECT_NEAR(r, r0, 1e-14);
    EXPECT_NEAR(p.x[i] * p.vx[i] + p.y[i] * p.vy[i], 0.0, 1e-13);  // no radial velocity
    const double l = p.x[i] * p.vy[i] - p.y[i] * p.vx[i], l0 = p0.x[j] * p0.vy[j] - p0.y[j] * p0.vx[j];
    turned = std::max(turned, std::abs(l - l0) / l0);
  }
  EXPECT_EQ(still_held, inner + outer);
  std::printf("%lld + %lld held to t = %.3f: largest relative change of a held particle's L %.2e; largest radial "
              "excursion of a free particle inside r = 0.35 %.2e, beyond r = 1.7 %.2e\n",
              static_cast<long long>(inner), static_cast<long long>(outer), sim.state().time, turned,
              free_moved_inner, free_moved_outer);
  EXPECT_GT(turned, 1e-6);
  EXPECT_GT(free_moved_inner, 1e-4);
  EXPECT_GT(free_moved_outer, 1e-4);
}

// The hold is a radial constraint: no torque. Without self-gravity (M_c = 1 in its place) every force is
// a central SPH pair force or the central body's, so the total angular momentum is conserved to
// rounding, while the held rings' own L changes by far more (they trade torque with the disk).
TEST(BoundaryRings, ConservesAngularMomentum) {
  Simulation sim(load_scene(hot_disk, {"particles=1500", "sph.inner_boundary=0.15", "sph.outer_boundary=0.2",
                                       "disk.temperature_exponent=2",
                                       "gravity.solver=none", "disk.central_mass=1.0"}));
  sim.initialise();
  auto ring_l = [&] {
    const Particles& p = sim.particles();
    double l = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (is_held(p, i)) l += p.m[i] * (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]);
    return l;
  };
  const double l0 = particle_budget(sim.particles(), sim.hydro()).lz, ring0 = ring_l();
  while (sim.state().time < 1.0) sim.step(1.0 - sim.state().time);
  const Particles& p = sim.particles();
  const double l = particle_budget(p, sim.hydro()).lz + sim.state().accreted.lz + sim.state().lost.lz;
  const double traded = std::abs(ring_l() - ring0) / std::abs(l0), drift = std::abs(l - l0) / std::abs(l0);
  std::printf("t = 1: the held rings' L changed by %.2e L0; |dL/L| of the whole %.2e\n", traded, drift);
  EXPECT_GT(traded, 1e-6);
  EXPECT_LT(drift, 1e-12);
}

// sph.boundary_spin = "fixed": each held particle keeps its initial angular momentum, so its angular
// velocity, and the constraint takes the torque of the forces on it. Without self-gravity every other
// force is central, so the particles' L plus the boundary's tally is conserved to rounding, while the
// tally itself is far from zero (the disk next to the rings is torqued by them). The energy tally
// closes the energy budget to the SPH's own error: without it the drift would be several times larger.
TEST(BoundaryRings, FixedSpinKeepsTheRotationAndTalliesTheTorque) {
  Simulation sim(load_scene(hot_disk, {"particles=1500", "sph.inner_boundary=0.15", "sph.outer_boundary=0.2",
                                       "sph.boundary_spin=fixed", "disk.temperature_exponent=2",
                                       "gravity.solver=none", "disk.central_mass=1.0"}));
  sim.initialise();
  const Particles p0 = sim.particles();
  const Budget b0 = particle_budget(p0, sim.hydro());
  while (sim.state().time < 1.0) sim.step(1.0 - sim.state().time);
  const Particles& p = sim.particles();
  const RunState& s = sim.state();
  double spin = 0;
  for (std::size_t i = 0, j = 0; i < p.size(); ++i) {
    while (p0.id[j] != p.id[i]) ++j;  // removal keeps the order
    if (!is_held(p, i)) continue;
    const double l = p.x[i] * p.vy[i] - p.y[i] * p.vx[i], l0 = p0.x[j] * p0.vy[j] - p0.y[j] * p0.vx[j];
    spin = std::max(spin, std::abs(l - l0) / l0);
    EXPECT_NEAR(std::hypot(p.x[i], p.y[i]), std::hypot(p0.x[j], p0.y[j]), 1e-14);
  }
  const Budget b = particle_budget(p, sim.hydro());
  const double l = b.lz + s.accreted.lz + s.lost.lz;
  const double taken = std::abs(s.boundary_lz) / std::abs(b0.lz), drift = std::abs(l + s.boundary_lz - b0.lz) / std::abs(b0.lz);
  const double e = b.energy() + s.accreted.energy + s.lost.energy;
  const double de = std::abs(e + s.boundary_energy - b0.energy()) / std::abs(b0.energy());
  const double de_untallied = std::abs(e - b0.energy()) / std::abs(b0.energy());
  std::printf("t = 1: a held particle's L changed by at most %.2e; the boundary took %.2e L0; |dL/L| with the "
              "tally %.2e; |dE/E| with the tally %.2e, without %.2e\n", spin, taken, drift, de, de_untallied);
  EXPECT_LT(spin, 1e-13);
  EXPECT_GT(taken, 1e-6);
  EXPECT_LT(drift, 1e-12);
  EXPECT_LT(de, de_untallied / 3);
}

// The hot disk of the study (4000 particles, T ~ sigma^2, the CTest grid) to t = 8, about half an orbit
// at r = 1.6: with the ring held inside r = 0.4 sigma over [0.7, 1.6] stays within 5 % (without it the
// same measure is 8 %, with the ring inside r = 0.25 4 %; results/sph/hot-disk/inner-boundary/).
TEST(BoundaryRings, InnerRingHoldsTheHotDiskOutsideIt) {
  const auto dir = temp_dir("inner_boundary_hot_disk");
  Simulation sim(load_scene(hot_disk, {"t_end=8", "run.outputs=[]", "sph.inner_boundary=0.3",
                                       "disk.temperature_exponent=2", "run.ignore_drift=true"}));
  sim.initialise();
  ASSERT_EQ(sim.run(dir, false), RunStatus::finished) << sim.message();
  const nlohmann::json s = read_series(dir);
  const double change = profile_change(s, 0.7);
  std::printf("hot disk with the inner boundary, t = 8: max |d sigma / sigma| over [0.7, 1.6] = %.4f, |dL/L| = %.2e\n",
              change, s["records"].back()["drift"]["angular_momentum"].get<double>());
  EXPECT_LT(change, 0.05);
  std::filesystem::remove_all(dir);
}

// The outer ring holds the rim: the same hot disk (inner ring w = 0.3) to t = 8. Without the outer ring
// the free rim spreads and the particle mass beyond r = 2 grows; with the particles placed beyond
// r = 1.8 held (sph.outer_boundary = 0.2) it does not (results/sph/hot-disk/README.md, "The outer ring").
TEST(BoundaryRings, OuterRingKeepsTheRimInside) {
  auto mass_beyond_2 = [](const Particles& p) {
    double m = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::hypot(p.x[i], p.y[i]) > 2) m += p.m[i];
    return m;
  };
  double grown[2] = {0, 0};
  for (int ring = 0; ring < 2; ++ring) {
    Simulation sim(load_scene(hot_disk, {"sph.inner_boundary=0.3", ring ? "sph.outer_boundary=0.2" : "sph.outer_boundary=0",
                                         "disk.temperature_exponent=2", "run.ignore_drift=true"}));
    sim.initialise();
    const double m0 = mass_beyond_2(sim.particles());
    while (sim.state().time < 8 - 1e-9) sim.step(8.0);
    grown[ring] = mass_beyond_2(sim.particles()) - m0;
  }
  std::printf("hot disk to t = 8: particle mass beyond r = 2 grew by %.2e without the outer ring, %.2e with it\n",
              grown[0], grown[1]);
  EXPECT_GT(grown[0], 1e-3);
  EXPECT_LT(grown[1], 1e-4);
}

TEST(InitialConditions, RimClampAffectsOnlyAThinLayer) {
  Simulation sim(load_scene(hot_disk, {"particles=3000", "disk.temperature=0.01"}));
  sim.initialise();
  const auto& r = sim.initial_report();
  // The paper's rim layer is ~6e-4 of the radius (docs/method.md §2); on particles the outermost ring or two.
  EXPECT_LT(r["rim_clamped_fraction"].get<double>(), 0.01);
  // The discrete disk starts in balance: -a_r = v_phi^2 / r with the code's own forces, and it
  // still holds after the forces are recomputed with the velocities (viscosity kept off by Balsara).
  const Particles& p = sim.particles();
  std::vector<double> residual;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    const double ar = (p.ax[i] * p.x[i] + p.ay[i] * p.y[i]) / r, v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
    if (v2 > 0) residual.push_back(std::abs(ar + v2 / r) / std::abs(ar));
  }
  std::sort(residual.begin(), residual.end());
  std::printf("equilibrium residual |a_r + v^2/r| / |a_r|: median %.2e, p99 %.2e\n", residual[residual.size() / 2],
              residual[residual.size() * 99 / 100]);
  EXPECT_LT(residual[residual.size() / 2], 1e-3);
}

// The hot disk's rim: with T ~ sigma (q = 1) the pressure acceleration diverges at the Maclaurin edge and
// the outer particles are clamped (pressure wins); with T ~ sigma^2 it stays finite and none are.
TEST(InitialConditions, TemperatureExponentTwoLeavesTheHotRimInBalance) {
  auto clamped = [](const std::string& q) {
    Simulation sim(load_scene(hot_disk, {"particles=3000", "disk.temperature_exponent=" + q}));
    sim.initialise();
    return sim.initial_report()["rim_clamped_fraction"].get<double>();
  };
  const double q1 = clamped("1"), q2 = clamped("2");
  std::printf("hot disk, clamped mass fraction: q = 1 %.4f, q = 2 %.4f\n", q1, q2);
  EXPECT_GT(q1, 0.03);
  EXPECT_LT(q2, 0.005);
}

// disk.inner_taper = w: sigma = Maclaurin * sin^2(pi (r - r_a) / (2 w)) over [r_a, r_a + w], so the
// profile and, with T ~ sigma^q, the temperature go to zero at the accretion radius with zero slope, the
// profile joins the Maclaurin disk with a continuous slope, and the particles carry the tapered mass
// (the ring placement inverts M(r) of the tapered profile).
TEST(InitialConditions, InnerTaperTakesTheProfileToZeroAtTheHole) {
  const Scene scene = load_scene(hot_disk, {"disk.inner_taper=0.2", "disk.temperature_exponent=2"});
  const DiskModel disk = DiskModel::from(scene);
  const double ra = scene.sph.accretion_radius, w = 0.2, e = 1e-6;
  EXPECT_EQ(disk.unperturbed(ra), 0.0);
  EXPECT_EQ(disk.temperature_at(ra), 0.0);
  EXPECT_LT(disk.unperturbed(ra + e) / disk.maclaurin(ra + e), 1e-10);                      // zero slope at r_a
  EXPECT_EQ(disk.unperturbed(ra + w + e), disk.maclaurin(ra + w + e));                      // untouched beyond
  EXPECT_NEAR(disk.unperturbed(ra + w - e), disk.maclaurin(ra + w - e), 1e-10);             // continuous
  // Slopes just inside and outside the joint (central differences): a kink would differ by about
  // sigma / w; the curvature over the 2e offset leaves about 1e-3 of it.
  const double j = ra + w;
  const double slope_in = (disk.unperturbed(j - e) - disk.unperturbed(j - 3 * e)) / (2 * e);
  const double slope_out = (disk.maclaurin(j + 3 * e) - disk.maclaurin(j + e)) / (2 * e);
  EXPECT_NEAR(slope_in, slope_out, 1e-2 * std::abs(slope_out));
  // The disk's mass on [r_a, R] by Simpson's rule against what the placement put on the particles.
  const int n = 20000;
  double mass = 0;
  for (int k = 0; k <= n; ++k) {
    const double r = ra + (disk.radius - ra) * k / n;
    mass += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * 2 * std::numbers::pi * r * disk.sigma(r);
  }
  mass *= (disk.radius - ra) / n / 3;
  PlacementReport report;
  place_disk(disk, 3000, ra, scene.sph.hydro.eta, 1, report);
  EXPECT_NEAR(report.mass_placed, mass, 1e-6 * mass);
  EXPECT_LT(mass, 0.5 - 1e-3);  // the taper removed mass: the test is not of the untapered disk
  std::printf("inner taper w = 0.2: mass placed %.6f, tapered profile %.6f\n", report.mass_placed, mass);
}

// rings.balanced = false gives the rings the rotation of the disk without them: v_phi^2(r) stays as
// smooth across a ring as the ringless disk's, while the balanced rings show their own pressure and
// gravity (a bump of v_phi^2 about a straight line through the ring's neighbourhood).
TEST(InitialConditions, UnbalancedRingsKeepTheSmoothRotation) {
  auto wiggle = [](const std::vector<std::string>& sets) {
    Simulation sim(load_scene(std::string(DISKGRAV_SCENES) + "/default.toml", sets));
    sim.initialise();
    const Particles& p = sim.particles();
    std::vector<double> r, v2;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double ri = std::hypot(p.x[i], p.y[i]);
      if (std::abs(ri - 1.2) < 0.12) {
        r.push_back(ri);
        v2.push_back(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      }
    }
    // Least-squares line through (r, v^2); the largest residual.
    const double n = static_cast<double>(r.size());
    double sr = 0, sv = 0, srr = 0, srv = 0;
    for (std::size_t k = 0; k < r.size(); ++k) sr += r[k], sv += v2[k], srr += r[k] * r[k], srv += r[k] * v2[k];
    const double b = (n * srv - sr * sv) / (n * srr - sr * sr), a = (sv - b * sr) / n;
    double worst = 0;
    for (std::size_t k = 0; k < r.size(); ++k) worst = std::max(worst, std::abs(v2[k] - a - b * r[k]));
    return worst;
  };
  const std::vector<std::string> common = {"particles=20000", "gravity.cell=0.08", "rings.amplitude=0.01"};
  auto with = [&](const char* s) { auto v = common; v.push_back(s); return v; };
  const double balanced = wiggle(with("rings.balanced=true")), unbalanced = wiggle(with("rings.balanced=false")),
               ringless = wiggle(with("rings.amplitude=0"));
  std::printf("max |v^2 - line| over r = 1.08..1.32: balanced %.2e, unbalanced %.2e, no rings %.2e\n", balanced, unbalanced,
              ringless);
  EXPECT_LT(unbalanced, 2 * ringless);
  EXPECT_GT(balanced, 3 * unbalanced);
}

// The Cullen-Dehnen switch in the rotating disk: the limiter xi (shear against compression) keeps the
// particles' alpha low where the flow is shear, where Balsara's switch leaves alpha |div v| / (|div v|
// + |curl v|) of the order of the noise's. Median over r in [0.5, 1.6] after t = 0.5 (3000 particles,
// T ~ sigma^2 so that no rim is clamped).
TEST(Viscosity, CullenDehnenStaysLowInTheRotatingDisk) {
  const auto dir = temp_dir("cullen_dehnen");
  Simulation sim(load_scene(hot_disk, {"particles=3000", "t_end=0.5", "run.outputs=[]", "disk.temperature_exponent=2",
                                       "sph.balsara=false", "sph.cullen_dehnen=true"}));
  sim.initialise();
  ASSERT_EQ(sim.run(dir, false), RunStatus::finished) << sim.message();
  const Particles& p = sim.particles();
  std::vector<double> alpha, balsara;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i], p.y[i]);
    if (r < 0.5 || r > 1.6) continue;
    alpha.push_back(p.alpha[i]);
    balsara.push_back(std::abs(p.divv[i]) / (std::abs(p.divv[i]) + std::abs(p.curlv[i])));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double a = median(alpha), f = median(balsara);
  std::printf("rotating disk at t = 0.5, r in [0.5, 1.6]: median Cullen-Dehnen alpha %.2e, Balsara factor %.2e\n",
              a, f);
  EXPECT_LT(a, 0.1 * f);
  std::filesystem::remove_all(dir);
}
