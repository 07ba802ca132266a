// Snapshot HDF5 layout: datasets named by Particles::fields(), attributes for the run state.
#include "diskgrav/sph/snapshot.hpp"

#include <fmt/format.h>

#include <cmath>

#include "diskgrav/atomic_output.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/provenance.hpp"

namespace diskgrav::sph {

namespace {

// Every double of a tally with its attribute suffix, shared by write and read.
struct TallyField {
  const char* name;
  double Tally::*member;
};
constexpr TallyField tally_fields[] = {{"mass", &Tally::mass}, {"px", &Tally::px}, {"py", &Tally::py},
                                       {"lz", &Tally::lz}, {"energy", &Tally::energy}};

struct StateField {
  const char* name;
  double RunState::*member;
};
constexpr StateField state_fields[] = {{"time", &RunState::time},
                                       {"energy0", &RunState::energy0},
                                       {"lz0", &RunState::lz0},
                                       {"rim_clamped_mass", &RunState::rim_clamped_mass},
                                       {"mass_not_placed", &RunState::mass_not_placed}};
// Written since the fixed-spin rings; absent (zero) in older snapshots.
constexpr StateField boundary_fields[] = {{"boundary_lz", &RunState::boundary_lz},
                                          {"boundary_energy", &RunState::boundary_energy},
                                          {"boundary_torque", &RunState::boundary_torque},
                                          {"boundary_power", &RunState::boundary_power}};
struct CountField {
  const char* name;
  std::int64_t RunState::*member;
};
constexpr CountField count_fields[] = {{"step", &RunState::step},
                                       {"next_output", &RunState::output},
                                       {"rim_clamped_count", &RunState::rim_clamped_count},
                                       {"gravity_iterations", &RunState::gravity_iterations}};

// A restart from a NaN or an infinity would run on with it (a NaN particle counted as lost, the drift
// NaN): every value read is refused unless finite, naming its dataset or attribute and index.
void require_finite(const std::filesystem::path& path, const std::string& name, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(fmt::format("{}: dataset '{}' holds {} at index {}; a restart needs finite values",
                                   path.string(), name, values[i], i));
}

double finite_attribute(const H5File& f, const std::string& name) {
  const double v = f.read_double(name);
  if (!std::isfinite(v))
    throw InputError(fmt::format("{}: attribute '{}' is {}; a restart needs finite values", f.path().string(), name, v));
  return v;
}

}  // namespace

void write_snapshot(const std::filesystem::path& path, const Snapshot& s, int threads) {
  AtomicOutput out(path);
  {
    H5File f = H5File::create(out.temp_path());
    const Particles& p = s.particles;
    const std::vector<std::size_t> shape{p.size()};
    for (const Particles::Field& field : Particles::fields()) f.write(field.name, p.*field.member, shape);
    f.write("id", p.id, shape);
    if (!s.warm_state.empty()) f.write("gravity_warm_state", s.warm_state, {s.warm_state.size()});
    for (const StateField& sf : state_fields) f.attribute(sf.name, s.state.*sf.member);
    for (const StateField& sf : boundary_fields) f.attribute(sf.name, s.state.*sf.member);
    for (const CountField& cf : count_fields) f.attribute(cf.name, s.state.*cf.member);
    for (auto [prefix, t] : {std::pair{"accreted", &s.state.accreted}, {"lost", &s.state.lost}}) {
      for (const TallyField& tf : tally_fields) f.attribute(fmt::format("{}_{}", prefix, tf.name), t->*tf.member);
      f.attribute(fmt::format("{}_count", prefix), static_cast<std::int64_t>(t->count));
    }
    f.attribute("scene", s.scene_name);
    f.attribute("scene_toml", s.scene_text);
    f.attribute("solver", s.solver);
    f.attribute("solver_options", s.solver_options);
    f.attribute("particles", static_cast<std::int64_t>(p.size()));
    write_attributes(f, collect_provenance(threads));
    f.close();
  }
  out.commit();
}

Snapshot read_snapshot(const std::filesystem::path& path) {
  const H5File f = H5File::open_read(path);
  Snapshot s;
  Particles& p = s.particles;
  const std::size_t n = static_cast<std::size_t>(f.read_int("particles"));
  for (const Particles::Field& field : Particles::fields()) {
    if (field.optional && !f.has_dataset(field.name)) {
      (p.*field.member).assign(n, 0.0);
      continue;
    }
    p.*field.member = f.read_1d(field.name);
    if ((p.*field.member).size() != n)
      throw InputError(fmt::format("{}: dataset '{}' has {} values, expected {}", path.string(), field.name,
                                   (p.*field.member).size(), n));
    require_finite(path, field.name, p.*field.member);
  }
  // id is stored as int64; the reader of this layer returns float64, exact below 2^53.
  const std::vector<double> id = f.read_1d("id");
  if (id.size() != n) throw InputError(fmt::format("{}: dataset 'id' has the wrong length", path.string()));
  require_finite(path, "id", id);
  p.id.assign(id.begin(), id.end());
  if (f.has_dataset("gravity_warm_state")) {
    s.warm_state = f.read_1d("gravity_warm_state");
    require_finite(path, "gravity_warm_state", s.warm_state);
  }
  for (const StateField& sf : state_fields) s.state.*sf.member = finite_attribute(f, sf.name);
  for (const StateField& sf : boundary_fields)
    if (f.has_attribute(sf.name)) s.state.*sf.member = finite_attribute(f, sf.name);
  for (const CountField& cf : count_fields) s.state.*cf.member = f.read_int(cf.name);
  for (auto [prefix, t] : {std::pair{"accreted", &s.state.accreted}, {"lost", &s.state.lost}}) {
    for (const TallyField& tf : tally_fields) t->*tf.member = finite_attribute(f, fmt::format("{}_{}", prefix, tf.name));
    t->count = f.read_int(fmt::format("{}_count", prefix));
  }
  s.scene_name = f.read_string("scene");
  s.scene_text = f.read_string("scene_toml");
  s.solver = f.read_string("solver");
  s.solver_options = f.read_string("solver_options");
  return s;
}

}  // namespace diskgrav::sph
