// Scene parsing: the default table, overlays checked key by key against it, typed extraction and the
// range checks of every value.
#include "diskgrav/sph/scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "diskgrav/error.hpp"

namespace diskgrav::sph {

namespace {

toml::table parse_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: {}", source, b.line, b.column, e.description()));
  }
}

bool is_number(const toml::node& n) { return n.is_integer() || n.is_floating_point(); }

// `value` may replace `current` (same type; an integer where a float is expected; an array of numbers
// where an array of numbers is expected).
bool compatible(const toml::node& current, const toml::node& value) {
  if (current.is_floating_point()) return is_number(value);
  if (current.is_array()) {
    if (!value.is_array()) return false;
    for (const auto& e : *value.as_array())
      if (!is_number(e)) return false;
    return true;
  }
  return current.type() == value.type();
}

// Assigns value at `key` of table t (which has the key), converting integers to floats where the
// default holds a float.
std::string type_name(const toml::node& n) {
  if (n.is_floating_point()) return "a number";
  if (n.is_integer()) return "an integer";
  if (n.is_boolean()) return "true or false";
  if (n.is_string()) return "a string";
  if (n.is_array()) return "an array of numbers";
  return "a table";
}

void assign(toml::table& t, const std::string& key, const toml::node& value, const std::string& where,
            const std::string& display) {
  toml::node* current = t.get(key);
  if (!compatible(*current, value))
    throw InputError(fmt::format("{}: scene key '{}' has the wrong type (expected {})", where, display, type_name(*current)));
  if (current->is_floating_point()) {
    t.insert_or_assign(key, value.value<double>().value());
  } else if (current->is_array()) {
    toml::array a;
    for (const auto& e : *value.as_array()) a.push_back(e.value<double>().value());
    t.insert_or_assign(key, std::move(a));
  } else {
    value.visit([&](const auto& v) { t.insert_or_assign(key, v); });
  }
}

// Overlays `over` onto `base`, refusing keys that `base` does not have.
void overlay(toml::table& base, const toml::table& over, const std::string& where, const std::string& prefix = "") {
  for (const auto& [k, v] : over) {
    const std::string key(k.str()), path = prefix.empty() ? key : prefix + "." + key;
    toml::node* b = base.get(key);
    if (!b) throw InputError(fmt::format("{}: unknown scene key '{}'", where, path));
    if (b->is_table()) {
      if (!v.is_table()) throw InputError(fmt::format("{}: '{}' must be a table", where, path));
      overlay(*b->as_table(), *v.as_table(), where, path);
    } else {
      assign(base, key, v, where, path);
    }
  }
}

// The table and leaf a --set key names, and its dotted path ("run.t_end" for "t_end").
struct ResolvedKey {
  toml::table* table;
  std::string leaf, path;
};

ResolvedKey resolve(toml::table& root, const std::string& key) {
  if (key == "particles") return {root["particles"].as_table(), "count", "particles.count"};
  const std::size_t dot = key.rfind('.');
  if (dot != std::string::npos) {
    toml::node* section = root.at_path(key.substr(0, dot)).node();
    const std::string leaf = key.substr(dot + 1);
    if (section && section->is_table() && section->as_table()->get(leaf) && !section->as_table()->get(leaf)->is_table())
      return {section->as_table(), leaf, key};
    throw InputError(fmt::format("--set: unknown scene key '{}'", key));
  }
  std::vector<ResolvedKey> found;
  if (root.get(key) && !root.get(key)->is_table()) found.push_back({&root, key, key});
  for (auto& [k, v] : root)
    if (v.is_table() && v.as_table()->get(key) && !v.as_table()->get(key)->is_table())
      found.push_back({v.as_table(), key, std::string(k.str()) + "." + key});
  if (found.empty()) throw InputError(fmt::format("--set: unknown scene key '{}'", key));
  if (found.size() > 1) throw InputError(fmt::format("--set: key '{}' is ambiguous; give its section", key));
  return found[0];
}

// The key and the value text of "key=value".
std::pair<std::string, std::string> split_set(const std::string& set) {
  const std::size_t eq = set.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(fmt::format("--set '{}': expected key=value", set));
  return {set.substr(0, eq), set.substr(eq + 1)};
}

void apply_set(toml::table& root, const std::string& set) {
  const auto [key, text] = split_set(set);
  auto [table, leaf, path] = resolve(root, key);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", text);  // a bare word: a string
  }
  const toml::node* current = table->get(leaf);
  if (current->is_string() && !parsed.get("v")->is_string()) parsed.insert_or_assign("v", text);
  assign(*table, leaf, *parsed.get("v"), "--set", key);
}

// Typed reads of the merged table (types were checked by the overlay; the default defines them all).
struct Reader {
  const toml::table& t;
  const toml::node& at(const char* path) const { return *t.at_path(path).node(); }
  double num(const char* path) const { return at(path).value<double>().value(); }
  std::int64_t integer(const char* path) const { return at(path).value<std::int64_t>().value(); }
  std::string str(const char* path) const { return at(path).value<std::string>().value(); }
  bool flag(const char* path) const { return at(path).value<bool>().value(); }
  std::vector<double> list(const char* path) const {
    std::vector<double> out;
    for (const auto& e : *at(path).as_array()) out.push_back(e.value<double>().value());
    return out;
  }
};

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

void check_positive(const char* key, double v) {
  require(std::isfinite(v) && v > 0, fmt::format("scene: {} = {} must be positive", key, v));
}

void check_non_negative(const char* key, double v) {
  require(std::isfinite(v) && v >= 0, fmt::format("scene: {} = {} must not be negative", key, v));
}

// ---- One reader per section: the typed struct, its range checks. ----

DiskSection read_disk(const Reader& r) {
  DiskSection d;
  d.mass = r.num("disk.mass");
  d.radius = r.num("disk.radius");
  d.central_mass = r.num("disk.central_mass");
  d.gamma = r.num("disk.gamma");
  d.temperature = r.num("disk.temperature");
  d.temperature_radius = r.num("disk.temperature_radius");
  d.temperature_exponent = r.num("disk.temperature_exponent");
  d.inner_taper = r.num("disk.inner_taper");
  check_positive("disk.mass", d.mass);
  check_positive("disk.radius", d.radius);
  check_non_negative("disk.central_mass", d.central_mass);
  check_positive("disk.temperature", d.temperature);
  check_positive("disk.temperature_radius", d.temperature_radius);
  require(d.temperature_radius < d.radius, "scene: disk.temperature_radius must lie inside the disk");
  check_non_negative("disk.temperature_exponent", d.temperature_exponent);
  check_non_negative("disk.inner_taper", d.inner_taper);
  return d;
}

RingsSection read_rings(const Reader& r, const DiskSection& disk) {
  RingsSection g;
  g.amplitude = r.num("rings.amplitude");
  g.width = r.num("rings.width");
  g.centres = r.list("rings.centres");
  g.balanced = r.flag("rings.balanced");
  check_non_negative("rings.amplitude", g.amplitude);
  check_positive("rings.width", g.width);
  for (double c : g.centres)
    require(c - g.width / 2 > 0 && c + g.width / 2 < disk.radius,
            fmt::format("scene: ring centre {} (width {}) must lie inside the disk", c, g.width));
  return g;
}

WaveSection read_wave(const Reader& r, const DiskSection& disk) {
  WaveSection w;
  w.amplitude = r.num("wave.amplitude");
  w.wavelength = r.num("wave.wavelength");
  w.centre = r.num("wave.centre");
  w.extent = r.num("wave.extent");
  w.fit_start = r.num("wave.fit_start");
  w.fit_end = r.num("wave.fit_end");
  require(std::isfinite(w.amplitude) && w.amplitude >= 0 && w.amplitude < 0.5,
          fmt::format("scene: wave.amplitude = {} must be 0 .. 0.5 (a linear perturbation)", w.amplitude));
  check_positive("wave.wavelength", w.wavelength);
  check_positive("wave.extent", w.extent);
  require(w.centre > 0 && w.centre < disk.radius, fmt::format("scene: wave.centre = {} must lie inside the disk", w.centre));
  check_non_negative("wave.fit_start", w.fit_start);
  require(w.fit_end > w.fit_start, "scene: wave.fit_end must be later than wave.fit_start");
  return w;
}

ParticlesSection read_particles(const Reader& r, const RingsSection& rings, const WaveSection& wave) {
  ParticlesSection p;
  p.count = r.integer("particles.count");
  p.seed = r.integer("particles.seed");
  p.glass_steps = r.integer("particles.glass_steps");
  require(p.count > 0 && p.count <= 100'000'000, fmt::format("scene: particles.count = {} must be 1 .. 1e8", p.count));
  require(p.glass_steps >= 0, "scene: particles.glass_steps must not be negative");
  // The unbalanced rings and the wave take v_phi from a rotation curve per particle ring, which a
  // glass does not have.
  require(p.glass_steps == 0 || ((rings.balanced || rings.amplitude == 0) && wave.amplitude == 0),
          "scene: particles.glass_steps > 0 needs rings.balanced = true and wave.amplitude = 0");
  return p;
}

BoundarySpin boundary_spin(const std::string& name) {
  if (name == "free") return BoundarySpin::free;
  if (name == "fixed") return BoundarySpin::fixed;
  throw InputError(fmt::format("scene: sph.boundary_spin = '{}' (known: free, fixed)", name));
}

SphSection read_sph(const Reader& r, const DiskSection& disk) {
  SphSection s;
  s.hydro.gamma = disk.gamma;
  s.hydro.eta = r.num("sph.eta");
  s.hydro.alpha = r.num("sph.alpha");
  s.hydro.balsara = r.flag("sph.balsara");
  s.hydro.cullen_dehnen = r.flag("sph.cullen_dehnen");
  s.hydro.integral_gradients = r.flag("sph.integral_gradients");
  s.courant = r.num("sph.courant");
  s.force_factor = r.num("sph.force_factor");
  s.accretion_radius = r.num("sph.accretion_radius");
  s.inner_boundary = r.num("sph.inner_boundary");
  s.outer_boundary = r.num("sph.outer_boundary");
  try {
    s.hydro.validate();  // disk.gamma, eta, alpha, the switches
  } catch (const InputError& e) {
    throw InputError(fmt::format("scene: {}", e.what()));
  }
  check_positive("sph.courant", s.courant);
  check_positive("sph.force_factor", s.force_factor);
  check_positive("sph.accretion_radius", s.accretion_radius);
  require(s.accretion_radius + disk.inner_taper < disk.radius,
          "scene: sph.accretion_radius + disk.inner_taper must lie inside the disk");
  check_non_negative("sph.inner_boundary", s.inner_boundary);
  require(s.accretion_radius + s.inner_boundary < disk.radius,
          fmt::format("scene: sph.accretion_radius + sph.inner_boundary = {} must lie inside the disk (radius {})",
                      s.accretion_radius + s.inner_boundary, disk.radius));
  check_non_negative("sph.outer_boundary", s.outer_boundary);
  require(s.accretion_radius + s.inner_boundary < disk.radius - s.outer_boundary,
          fmt::format("scene: sph.outer_boundary = {} reaches the inner boundary or the accretion radius (disk radius {})",
                      s.outer_boundary, disk.radius));
  s.boundary_spin = boundary_spin(r.str("sph.boundary_spin"));
  return s;
}

// The keys of both grids are checked whichever is chosen (a scene stays valid when --set switches it);
// the chosen one becomes the factory's config.
GravitySection read_gravity(const Reader& r) {
  const std::string solver = r.str("gravity.solver"), mode = r.str("gravity.mode");
  const std::int64_t threads = r.integer("gravity.threads"), nphi = r.integer("gravity.nphi");
  const std::int64_t budget = r.integer("gravity.budget"), max_iter = r.integer("gravity.max_iter");
  const double cell = r.num("gravity.cell"), half_width = r.num("gravity.half_width"), hr = r.num("gravity.hr");
  const double radius = r.num("gravity.radius"), tolerance = r.num("gravity.tolerance");
  require(solver == "cartesian" || solver == "cylindrical" || solver == "polar" || solver == "none",
          fmt::format("scene: gravity.solver = '{}' (known: cartesian, cylindrical, polar, none)", solver));
  require(threads >= 0, "scene: gravity.threads must not be negative");
  check_positive("gravity.cell", cell);
  check_positive("gravity.half_width", half_width);
  check_positive("gravity.hr", hr);
  require(nphi >= 4 && nphi % 2 == 0, fmt::format("scene: gravity.nphi = {} must be even and >= 4", nphi));
  check_positive("gravity.radius", radius);
  require(mode == "budget" || mode == "tolerance",
          fmt::format("scene: gravity.mode = '{}' (known: budget, tolerance)", mode));
  const long most = SolveControl::max_sweeps;
  require(budget >= 1 && budget <= most, fmt::format("scene: gravity.budget = {} must be 1 .. {}", budget, most));
  require(tolerance > 0 && tolerance < 1, fmt::format("scene: gravity.tolerance = {} must lie in (0, 1)", tolerance));
  require(max_iter >= 1 && max_iter <= most, fmt::format("scene: gravity.max_iter = {} must be 1 .. {}", max_iter, most));
  GravitySection g;
  if (solver == "none") return g;
  try {
    SolverNames names;
    names.planner = r.str("gravity.planner");
    names.kernel = r.str("gravity.kernel");
    names.accel = r.str("gravity.accel");
    const SolverKind kind = parse_solver_kind(solver);
    if (kind == SolverKind::cartesian) {
      CartesianOptions o;
      o.threads = static_cast<int>(threads);
      g.solver = SolverConfig::square(half_width, cell, o);
    } else if (kind == SolverKind::polar) {
      // The polar convolution solver on the cylinder's in-plane cells (docs/polar-solver.md).
      PolarOptions o;
      o.threads = static_cast<int>(threads);
      const CylindricalGrid cells = SolverConfig::cylinder(radius, hr, static_cast<int>(nphi)).cylindrical_grid;
      g.solver = SolverConfig::of_grid(PolarGrid::uniform(cells), o);
    } else {
      CylindricalOptions o;
      o.threads = static_cast<int>(threads);
      o.control.start = StartMode::warm;  // from the previous step's solution
      if (mode == "budget") {
        o.control.budget = budget;
      } else {
        o.control.tol = tolerance;
        o.control.max_iter = max_iter;
      }
      g.solver = SolverConfig::cylinder(radius, hr, static_cast<int>(nphi), o);
    }
    g.solver->set_names(names);
    g.solver->validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("scene: gravity ({}): {}", solver, e.what()));
  }
  return g;
}

RunSection read_run(const Reader& r) {
  RunSection u;
  u.t_end = r.num("run.t_end");
  u.outputs = r.list("run.outputs");
  u.dt_max = r.num("run.dt_max");
  u.max_steps = r.integer("run.max_steps");
  u.max_energy_drift = r.num("run.max_energy_drift");
  u.max_angmom_drift = r.num("run.max_angmom_drift");
  u.ignore_drift = r.flag("run.ignore_drift");
  check_positive("run.t_end", u.t_end);
  for (double o : u.outputs)
    require(std::isfinite(o) && o > 0, fmt::format("scene: run.outputs holds {}; times must be positive", o));
  check_positive("run.dt_max", u.dt_max);
  require(u.max_steps >= 0, "scene: run.max_steps must not be negative");
  check_positive("run.max_energy_drift", u.max_energy_drift);
  check_positive("run.max_angmom_drift", u.max_angmom_drift);
  return u;
}

DiagnosticsSection read_diagnostics(const Reader& r) {
  DiagnosticsSection d;
  d.r_max = r.num("diagnostics.r_max");
  d.bins = r.integer("diagnostics.bins");
  d.fourier_bins = r.integer("diagnostics.fourier_bins");
  d.clump_sigma = r.num("diagnostics.clump_sigma");
  d.every = r.num("diagnostics.every");
  check_positive("diagnostics.r_max", d.r_max);
  require(d.bins >= 2 && d.bins <= 100000, "scene: diagnostics.bins must be 2 .. 1e5");
  require(d.fourier_bins >= 1 && d.fourier_bins <= 10000, "scene: diagnostics.fourier_bins must be 1 .. 1e4");
  check_positive("diagnostics.clump_sigma", d.clump_sigma);
  check_non_negative("diagnostics.every", d.every);
  return d;
}

Scene extract(const toml::table& t) {
  const Reader r{t};
  Scene s;
  s.name = r.str("name");
  s.disk = read_disk(r);
  s.rings = read_rings(r, s.disk);
  s.wave = read_wave(r, s.disk);
  s.particles = read_particles(r, s.rings, s.wave);
  s.sph = read_sph(r, s.disk);
  s.gravity = read_gravity(r);
  s.run = read_run(r);
  s.diagnostics = read_diagnostics(r);
  // The disk must fit where particles are kept, with room for the rim to move.
  require(s.disk.radius < s.kept_radius(),
          fmt::format("scene: the disk (radius {}) is larger than the gravity grid's kept region (radius {})",
                      s.disk.radius, s.kept_radius()));
  std::ostringstream text;
  text << t;
  s.text = text.str();
  return s;
}

Scene build(toml::table t, const std::vector<std::string>& sets) {
  for (const std::string& set : sets) apply_set(t, set);
  return extract(t);
}

}  // namespace

double Scene::kept_radius() const { return gravity.solver ? gravity.solver->kept_radius() : INFINITY; }

Scene load_scene(const std::string& path, const std::vector<std::string>& sets) {
  toml::table t = parse_text(default_scene_text(), "default scene");
  if (!path.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
      throw InputError(fmt::format("{}: is not a scene file (a folder or a device)", path));
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open scene file", path));
    std::stringstream buffer;
    buffer << in.rdbuf();
    overlay(t, parse_text(buffer.str(), path), path);
  }
  return build(std::move(t), sets);
}

void check_restart_sets(const std::vector<std::string>& sets) {
  toml::table t = parse_text(default_scene_text(), "default scene");
  for (const std::string& set : sets) {
    const std::string path = resolve(t, split_set(set).first).path;
    if (!path.starts_with("run.") && !path.starts_with("diagnostics."))
      throw InputError(fmt::format("--set {}: a restart continues the snapshot's scene; only run.* and "
                                   "diagnostics.* keys may change (this is {})", set, path));
  }
}

Scene scene_from_text(const std::string& text, const std::vector<std::string>& sets) {
  toml::table t = parse_text(default_scene_text(), "default scene");
  overlay(t, parse_text(text, "snapshot scene"), "snapshot scene");
  return build(std::move(t), sets);
}

}  // namespace diskgrav::sph
