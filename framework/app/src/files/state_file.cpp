#include <millsim/error.hpp>
#include <millsim/app/files/state_file.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/version.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace millsim {

namespace fs = std::filesystem;

namespace {

std::string material_list(const Scene& scene) {
  std::string names;
  for (const Material& m : scene.materials) names += (names.empty() ? "" : "\n") + m.name;
  return names;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

template <class T>
std::vector<std::int32_t> as_int32(const std::vector<T>& values) {
  return std::vector<std::int32_t>(values.begin(), values.end());
}

void write_contacts(H5File& h5, const ContactList& c) {
  h5.write("/contacts/a", as_int32(c.a));
  h5.write("/contacts/b", as_int32(c.b));
  h5.write("/contacts/body", as_int32(c.body));
  std::vector<std::int32_t> kind(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) kind[k] = static_cast<std::int32_t>(c.kind[k]);
  h5.write("/contacts/kind", kind);
  h5.write("/contacts/normal", c.normal);
  for (std::size_t h = 0; h < c.history_names().size(); ++h)
    h5.write("/contacts/history/" + c.history_names()[h], c.history(static_cast<int>(h)));
  h5.set_attribute("/contacts", "facet_identity_per_mesh", std::int64_t{c.facet_identity_per_mesh});
}

/// Plugin states under /plugins/<key>/<array> (format 3; none before), a checkpoint's states of
/// the application's outputs under /app/<key>/<array>.
void write_plugin_states(H5File& h5, const std::map<std::string, PluginState>& plugins, const std::string& group = "/plugins") {
  for (const auto& [key, arrays] : plugins)
    for (const auto& [name, values] : arrays) h5.write(group + "/" + key + "/" + name, values);
}

std::map<std::string, PluginState> read_plugin_states(const H5File& h5, const std::string& group = "/plugins") {
  std::map<std::string, PluginState> plugins;
  if (!h5.has(group)) return plugins;
  for (const std::string& key : h5.members(group))
    for (const std::string& name : h5.members(group + "/" + key))
      plugins[key][name] = h5.read_doubles(group + "/" + key + "/" + name);
  return plugins;
}

/// The spheres' ids: rows are in the saved run's memory order (format 2), or ids are the rows
/// (format 1, before reordering).
void read_ids(const H5File& h5, Spheres& s) {
  if (!h5.has("/spheres/id")) {
    for (std::size_t i = 0; i < s.size(); ++i) s.id[i] = static_cast<int>(i);
    return;
  }
  const auto id = h5.read_ints("/spheres/id");
  if (id.size() != s.size()) throw InputError(h5.path().string() + ": /spheres/id has the wrong length");
  std::vector<char> seen(s.size(), 0);
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (id[i] < 0 || id[i] >= static_cast<long long>(s.size()) || seen[id[i]])
      throw InputError(h5.path().string() + ": /spheres/id: row " + std::to_string(i) +
                       " repeats an id or has one outside 0 .. " + std::to_string(s.size() - 1));
    seen[id[i]] = 1;
    s.id[i] = static_cast<int>(id[i]);
  }
}

void read_spheres(const H5File& h5, Scene& scene) {
  Spheres& s = scene.spheres;
  const std::vector<Vec3> x = h5.read_vec3("/spheres/x");
  if (x.size() != s.size())
    throw InputError(h5.path().string() + ": the state holds " + std::to_string(x.size()) + " spheres, the scenario's "
                     "bodies " + std::to_string(s.size()) + ": a state continues the scene it was saved from");
  const std::vector<std::string> names = split_lines(h5.string_attribute("/spheres", "materials"));
  std::vector<int> material_of_file(names.size());
  for (std::size_t m = 0; m < names.size(); ++m) {
    material_of_file[m] = scene.material_index(names[m]);
    if (material_of_file[m] < 0)
      throw InputError(h5.path().string() + ": the state's material '" + names[m] + "' is not among the scenario's");
  }
  const auto material = h5.read_ints("/spheres/material");
  const auto r = h5.read_doubles("/spheres/radius");
  const auto m = h5.read_doubles("/spheres/mass");
  const auto v = h5.read_vec3("/spheres/v");
  const auto w = h5.read_vec3("/spheres/w");
  const std::string file = h5.path().string();
  for (const auto& [name, rows] : {std::pair{"material", material.size()}, {"radius", r.size()}, {"mass", m.size()},
                                   {"v", v.size()}, {"w", w.size()}})
    if (rows != s.size())
      throw InputError(file + ": /spheres/" + name + " has " + std::to_string(rows) + " rows, /spheres/x " +
                       std::to_string(s.size()) + ": the file is damaged");
  read_ids(h5, s);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string sphere = file + ": sphere " + std::to_string(i) + ": ";
    if (material[i] < 0 || material[i] >= static_cast<int>(names.size()))
      throw InputError(sphere + "/spheres/material is no valid material index");
    if (!(r[i] > 0.0 && std::isfinite(r[i]) && m[i] > 0.0 && std::isfinite(m[i])))
      throw InputError(sphere + "expected a finite radius and mass > 0");
    if (!x[i].allFinite() || !v[i].allFinite() || !w[i].allFinite())
      throw InputError(sphere + "expected a finite position, velocity and angular velocity");
    s.x[i] = x[i];
    s.v[i] = v[i];
    s.w[i] = w[i];
    s.r[i] = r[i];
    s.m[i] = m[i];
    s.inertia[i] = 0.4 * m[i] * r[i] * r[i];
    s.material[i] = material_of_file[material[i]];
    s.f[i].setZero();
    s.torque[i].setZero();
  }
}

/// Whether a saved contact can be taken up: sphere a (and sphere b of a pair) in the scene, a
/// known kind, no negative index. A facet or plane the scene no longer has is not refused: the
/// contact matches no new one and its history lapses, as when a state continues with other
/// meshes or planes (docs/state.md).
bool contact_is_readable(const Scene& scene, int kind, int a, int b, int body) {
  const auto sphere = [&](int index) { return index >= 0 && static_cast<std::size_t>(index) < scene.spheres.size(); };
  if (!sphere(a)) return false;
  switch (kind) {
    case static_cast<int>(ContactKind::sphere_sphere): return sphere(b);
    case static_cast<int>(ContactKind::sphere_facet): return b >= 0 && body >= 0;
    case static_cast<int>(ContactKind::sphere_plane): return b >= 0;
    default: return false;
  }
}

void read_contacts(const H5File& h5, const Scene& scene, ContactList& c) {
  const auto a = h5.read_ints("/contacts/a");
  const auto b = h5.read_ints("/contacts/b");
  const auto body = h5.read_ints("/contacts/body");
  const auto kind = h5.read_ints("/contacts/kind");
  const auto normal = h5.read_vec3("/contacts/normal");
  const std::string bad = h5.path().string() + ": /contacts: ";
  if (b.size() != a.size() || body.size() != a.size() || kind.size() != a.size() || normal.size() != a.size())
    throw InputError(bad + "columns of different lengths");
  c.clear();
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!contact_is_readable(scene, kind[k], a[k], b[k], body[k]) || !normal[k].allFinite())
      throw InputError(bad + "contact " + std::to_string(k) +
                       " refers to no sphere of the scene, has an unknown kind, a negative index or a non-finite normal");
    c.add(static_cast<ContactKind>(kind[k]), a[k], b[k], body[k], normal[k], 0.0, Vec3::Zero());
  }
  c.facet_identity_per_mesh = h5.int_attribute("/contacts", "facet_identity_per_mesh") != 0;
  for (const std::string& name : h5.members("/contacts/history")) {
    const auto values = h5.read_doubles("/contacts/history/" + name);
    if (values.size() != a.size()) throw InputError(bad + "history column " + name + " has the wrong length");
    if (!std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); }))
      throw InputError(bad + "history column " + name + " holds a non-finite value");
    c.history(c.add_history_column(name)) = values;
  }
}

}  // namespace

void write_state(const fs::path& file, const Scene& scene, const SavedState& state) {
  const StateHeader& header = state.header;
  H5File h5 = H5File::create(file);
  h5.set_attribute("/", "format", std::string("millsim-state"));
  h5.set_attribute("/", "format_version", state_format_version);
  h5.set_attribute("/", "millsim_version", std::string(MILLSIM_VERSION));
  h5.set_attribute("/", "scenario", header.scenario);
  h5.set_attribute("/", "time_s", header.time);
  h5.set_attribute("/", "step", header.step);
  h5.set_attribute("/", "dt_s", header.dt);
  h5.set_attribute("/", "velocities_staggered", std::int64_t{header.staggered});
  h5.set_attribute("/", "time_origin_s", header.time_origin);
  h5.set_attribute("/", "step_origin", header.step_origin);
  const Spheres& s = scene.spheres;
  h5.write("/spheres/x", s.x);
  h5.write("/spheres/v", s.v);
  h5.write("/spheres/w", s.w);
  h5.write("/spheres/radius", s.r);
  h5.write("/spheres/mass", s.m);
  h5.write("/spheres/material", as_int32(s.material));
  h5.write("/spheres/id", as_int32(s.id));
  h5.set_attribute("/spheres", "materials", material_list(scene));
  write_contacts(h5, state.contacts);
  write_plugin_states(h5, state.plugins);
  if (!state.energy_work.empty()) h5.write("/energy_work", state.energy_work);
  write_plugin_states(h5, state.app, "/app");
}

SavedState read_state(const fs::path& file, Scene& scene) {
  H5File h5 = H5File::open(file);
  if (!h5.has("/spheres") || h5.string_attribute("/", "format") != "millsim-state")
    throw InputError(file.string() + ": not a millsim state file (no format attribute 'millsim-state')");
  const std::int64_t version = h5.int_attribute("/", "format_version");
  if (version > state_format_version)
    throw InputError(file.string() + ": state format version " + std::to_string(version) + " is newer than this millsim reads (" +
                     std::to_string(state_format_version) + ")");
  SavedState state;
  state.file = file;
  state.header.scenario = h5.string_attribute("/", "scenario");
  state.header.time = h5.double_attribute("/", "time_s");
  state.header.step = h5.int_attribute("/", "step");
  state.header.dt = h5.double_attribute("/", "dt_s");
  state.header.staggered = h5.int_attribute("/", "velocities_staggered") != 0;
  state.header.time_origin = h5.double_attribute("/", "time_origin_s");
  state.header.step_origin = h5.int_attribute("/", "step_origin");
  read_spheres(h5, scene);
  read_contacts(h5, scene, state.contacts);
  state.plugins = read_plugin_states(h5);
  if (h5.has("/energy_work")) state.energy_work = h5.read_doubles("/energy_work");
  state.app = read_plugin_states(h5, "/app");
  scene.time = state.header.time;
  scene.step = state.header.step;
  return state;
}

void write_state_file(const fs::path& file, const Simulation& simulation) {
  write_state(file, simulation.scene(), simulation.saved_state());
}

void read_state_file(const fs::path& file, Simulation& simulation) {
  const std::vector<int> ids_before = simulation.scene().spheres.id;
  const SavedState state = read_state(file, simulation.scene());
  simulation.adopt_state(state, ids_before);
}

}  // namespace millsim
