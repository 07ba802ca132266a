// Scene parsing: the default table, overlays checked key by key against it, typed extraction and the
// range checks of every value.
#include "diskgrav/sph/scene.hpp"

#include <fmt/format.h>

#include <cmath>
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

// The section and leaf of a --set key.
std::pair<toml::table*, std::string> resolve(toml::table& root, const std::string& key) {
  if (key == "particles") return {root["particles"].as_table(), "count"};
  const std::size_t dot = key.rfind('.');
  if (dot != std::string::npos) {
    toml::node* section = root.at_path(key.substr(0, dot)).node();
    const std::string leaf = key.substr(dot + 1);
    if (section && section->is_table() && section->as_table()->get(leaf) && !section->as_table()->get(leaf)->is_table())
      return {section->as_table(), leaf};
    throw InputError(fmt::format("--set: unknown scene key '{}'", key));
  }
  std::vector<toml::table*> found;
  if (root.get(key) && !root.get(key)->is_table()) found.push_back(&root);
  for (auto& [k, v] : root)
    if (v.is_table() && v.as_table()->get(key) && !v.as_table()->get(key)->is_table()) found.push_back(v.as_table());
  if (found.empty()) throw InputError(fmt::format("--set: unknown scene key '{}'", key));
  if (found.size() > 1) throw InputError(fmt::format("--set: key '{}' is ambiguous; give its section", key));
  return {found[0], key};
}

void apply_set(toml::table& root, const std::string& set) {
  const std::size_t eq = set.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(fmt::format("--set '{}': expected key=value", set));
  const std::string key = set.substr(0, eq), text = set.substr(eq + 1);
  auto [table, leaf] = resolve(root, key);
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

Scene extract(const toml::table& t) {
  const Reader r{t};
  Scene s;
  s.name = r.str("name");
  s.disk_mass = r.num("disk.mass");
  s.disk_radius = r.num("disk.radius");
  s.central_mass = r.num("disk.central_mass");
  s.gamma = r.num("disk.gamma");
  s.temperature = r.num("disk.temperature");
  s.temperature_radius = r.num("disk.temperature_radius");
  s.temperature_exponent = r.num("disk.temperature_exponent");
  s.inner_taper = r.num("disk.inner_taper");
  s.ring_amplitude = r.num("rings.amplitude");
  s.ring_width = r.num("rings.width");
  s.ring_centres = r.list("rings.centres");
  s.rings_balanced = r.flag("rings.balanced");
  s.wave_amplitude = r.num("wave.amplitude");
  s.wave_length = r.num("wave.wavelength");
  s.wave_centre = r.num("wave.centre");
  s.wave_extent = r.num("wave.extent");
  s.wave_fit_start = r.num("wave.fit_start");
  s.wave_fit_end = r.num("wave.fit_end");
  s.particles = r.integer("particles.count");
  s.seed = r.integer("particles.seed");
  s.glass_steps = r.integer("particles.glass_steps");
  s.eta = r.num("sph.eta");
  s.alpha = r.num("sph.alpha");
  s.balsara = r.flag("sph.balsara");
  s.cullen_dehnen = r.flag("sph.cullen_dehnen");
  s.integral_gradients = r.flag("sph.integral_gradients");
  s.courant = r.num("sph.courant");
  s.force_factor = r.num("sph.force_factor");
  s.accretion_radius = r.num("sph.accretion_radius");
  s.inner_boundary = r.num("sph.inner_boundary");
  s.outer_boundary = r.num("sph.outer_boundary");
  s.boundary_spin = r.str("sph.boundary_spin");
  s.solver = r.str("gravity.solver");
  s.threads = r.integer("gravity.threads");
  s.planner = r.str("gravity.planner");
  s.cell = r.num("gravity.cell");
  s.half_width = r.num("gravity.half_width");
  s.kernel = r.str("gravity.kernel");
  s.accel = r.str("gravity.accel");
  s.hr = r.num("gravity.hr");
  s.nphi = r.integer("gravity.nphi");
  s.radius = r.num("gravity.radius");
  s.mode = r.str("gravity.mode");
  s.budget = r.integer("gravity.budget");
  s.tolerance = r.num("gravity.tolerance");
  s.max_iter = r.integer("gravity.max_iter");
  s.t_end = r.num("run.t_end");
  s.outputs = r.list("run.outputs");
  s.dt_max = r.num("run.dt_max");
  s.max_steps = r.integer("run.max_steps");
  s.max_energy_drift = r.num("run.max_energy_drift");
  s.max_angmom_drift = r.num("run.max_angmom_drift");
  s.ignore_drift = r.flag("run.ignore_drift");
  s.r_max = r.num("diagnostics.r_max");
  s.bins = r.integer("diagnostics.bins");
  s.fourier_bins = r.integer("diagnostics.fourier_bins");
  s.clump_sigma = r.num("diagnostics.clump_sigma");
  s.diagnostics_every = r.num("diagnostics.every");

  check_positive("disk.mass", s.disk_mass);
  check_positive("disk.radius", s.disk_radius);
  check_non_negative("disk.central_mass", s.central_mass);
  check_positive("disk.gamma - 1", s.gamma - 1);
  check_positive("disk.temperature", s.temperature);
  check_positive("disk.temperature_radius", s.temperature_radius);
  require(s.temperature_radius < s.disk_radius, "scene: disk.temperature_radius must lie inside the disk");
  check_non_negative("disk.temperature_exponent", s.temperature_exponent);
  check_non_negative("disk.inner_taper", s.inner_taper);
  check_non_negative("rings.amplitude", s.ring_amplitude);
  check_positive("rings.width", s.ring_width);
  for (double c : s.ring_centres)
    require(c - s.ring_width / 2 > 0 && c + s.ring_width / 2 < s.disk_radius,
            fmt::format("scene: ring centre {} (width {}) must lie inside the disk", c, s.ring_width));
  require(std::isfinite(s.wave_amplitude) && s.wave_amplitude >= 0 && s.wave_amplitude < 0.5,
          fmt::format("scene: wave.amplitude = {} must be 0 .. 0.5 (a linear perturbation)", s.wave_amplitude));
  check_positive("wave.wavelength", s.wave_length);
  check_positive("wave.extent", s.wave_extent);
  require(s.wave_centre > 0 && s.wave_centre < s.disk_radius,
          fmt::format("scene: wave.centre = {} must lie inside the disk", s.wave_centre));
  check_non_negative("wave.fit_start", s.wave_fit_start);
  require(s.wave_fit_end > s.wave_fit_start, "scene: wave.fit_end must be later than wave.fit_start");
  require(s.particles > 0 && s.particles <= 100'000'000,
          fmt::format("scene: particles.count = {} must be 1 .. 1e8", s.particles));
  require(s.glass_steps >= 0, "scene: particles.glass_steps must not be negative");
  // The unbalanced rings and the wave take v_phi from a rotation curve per particle ring, which a
  // glass does not have.
  require(s.glass_steps == 0 || ((s.rings_balanced || s.ring_amplitude == 0) && s.wave_amplitude == 0),
          "scene: particles.glass_steps > 0 needs rings.balanced = true and wave.amplitude = 0");
  check_positive("sph.eta", s.eta);
  check_non_negative("sph.alpha", s.alpha);
  require(!(s.balsara && s.cullen_dehnen),
          "scene: sph.cullen_dehnen replaces the Balsara switch: set sph.balsara = false with it");
  check_positive("sph.courant", s.courant);
  check_positive("sph.force_factor", s.force_factor);
  check_positive("sph.accretion_radius", s.accretion_radius);
  require(s.accretion_radius + s.inner_taper < s.disk_radius,
          "scene: sph.accretion_radius + disk.inner_taper must lie inside the disk");
  check_non_negative("sph.inner_boundary", s.inner_boundary);
  require(s.accretion_radius + s.inner_boundary < s.disk_radius,
          fmt::format("scene: sph.accretion_radius + sph.inner_boundary = {} must lie inside the disk (radius {})",
                      s.accretion_radius + s.inner_boundary, s.disk_radius));
  check_non_negative("sph.outer_boundary", s.outer_boundary);
  require(s.accretion_radius + s.inner_boundary < s.disk_radius - s.outer_boundary,
          fmt::format("scene: sph.outer_boundary = {} reaches the inner boundary or the accretion radius (disk radius {})",
                      s.outer_boundary, s.disk_radius));
  require(s.boundary_spin == "free" || s.boundary_spin == "fixed",
          fmt::format("scene: sph.boundary_spin = '{}' (known: free, fixed)", s.boundary_spin));
  require(s.solver == "cartesian" || s.solver == "cylindrical" || s.solver == "none",
          fmt::format("scene: gravity.solver = '{}' (known: cartesian, cylindrical, none)", s.solver));
  require(s.threads >= 0, "scene: gravity.threads must not be negative");
  check_positive("gravity.cell", s.cell);
  check_positive("gravity.half_width", s.half_width);
  check_positive("gravity.hr", s.hr);
  require(s.nphi >= 4 && s.nphi % 2 == 0, fmt::format("scene: gravity.nphi = {} must be even and >= 4", s.nphi));
  check_positive("gravity.radius", s.radius);
  require(s.mode == "budget" || s.mode == "tolerance",
          fmt::format("scene: gravity.mode = '{}' (known: budget, tolerance)", s.mode));
  require(s.budget >= 1, "scene: gravity.budget must be at least 1");
  check_positive("gravity.tolerance", s.tolerance);
  require(s.max_iter >= 1, "scene: gravity.max_iter must be at least 1");
  check_positive("run.t_end", s.t_end);
  for (double o : s.outputs)
    require(std::isfinite(o) && o > 0, fmt::format("scene: run.outputs holds {}; times must be positive", o));
  check_positive("run.dt_max", s.dt_max);
  require(s.max_steps >= 0, "scene: run.max_steps must not be negative");
  check_positive("run.max_energy_drift", s.max_energy_drift);
  check_positive("run.max_angmom_drift", s.max_angmom_drift);
  check_positive("diagnostics.r_max", s.r_max);
  require(s.bins >= 2 && s.bins <= 100000, "scene: diagnostics.bins must be 2 .. 1e5");
  require(s.fourier_bins >= 1 && s.fourier_bins <= 10000, "scene: diagnostics.fourier_bins must be 1 .. 1e4");
  check_positive("diagnostics.clump_sigma", s.clump_sigma);
  check_non_negative("diagnostics.every", s.diagnostics_every);
  // The disk must fit where particles are kept, with room for the rim to move.
  if (s.solver != "none")
    require(s.disk_radius < s.kept_radius(),
            fmt::format("scene: the disk (radius {}) is larger than the gravity grid's kept region (radius {})",
                        s.disk_radius, s.kept_radius()));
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

double Scene::kept_radius() const {
  if (solver == "cartesian") return half_width - cell;
  if (solver == "cylindrical") return std::floor(radius / hr) * hr - 2 * hr;
  return INFINITY;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& sets) {
  toml::table t = parse_text(default_scene_text(), "default scene");
  if (!path.empty()) {
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open scene file", path));
    std::stringstream buffer;
    buffer << in.rdbuf();
    overlay(t, parse_text(buffer.str(), path), path);
  }
  return build(std::move(t), sets);
}

Scene scene_from_text(const std::string& text, const std::vector<std::string>& sets) {
  toml::table t = parse_text(default_scene_text(), "default scene");
  overlay(t, parse_text(text, "snapshot scene"), "snapshot scene");
  return build(std::move(t), sets);
}

}  // namespace diskgrav::sph
