#include <millsim/atomic_file.hpp>
#include <millsim/app/wear/wear_output.hpp>
#include <millsim/app/wear/wear_units.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/io/meshes.hpp>
#include <millsim/version.hpp>

#include <cmath>
#include <map>
#include <numbers>

namespace millsim {

namespace fs = std::filesystem;

namespace {

/// The model's sums must cover every facet of every mesh: a plugin that hands other shapes is a
/// bug in that plugin, reported by name rather than written as a silently wrong file.
void check_shape(const std::string& key, const Scene& scene, const std::vector<std::vector<double>>& field,
                 const char* what, bool optional) {
  if (optional && field.empty()) return;
  bool fits = field.size() == scene.meshes.size();
  for (std::size_t m = 0; fits && m < field.size(); ++m) fits = field[m].size() == scene.meshes[m].facets();
  if (!fits)
    throw std::runtime_error("wear model " + key + " handed " + what +
                             " that do not match the scene's meshes (one value per facet of every mesh expected)");
}

std::vector<std::int32_t> as_ints(const std::vector<int>& values) { return {values.begin(), values.end()}; }

/// Each facet's index within its plate (facets are in plate order): -1 for a mesh without plates.
std::vector<std::int32_t> local_facet_index(const Mesh& mesh) {
  std::vector<std::int32_t> local(mesh.facets(), -1);
  std::int32_t first = 0;
  for (std::size_t f = 0; f < mesh.facets(); ++f) {
    if (mesh.plate[f] < 0) continue;
    if (f == 0 || mesh.plate[f] != mesh.plate[f - 1]) first = static_cast<std::int32_t>(f);
    local[f] = static_cast<std::int32_t>(f) - first;
  }
  return local;
}

std::vector<double> per_area(const std::vector<double>& value, const Mesh& mesh, double seconds) {
  std::vector<double> out(value.size());
  for (std::size_t f = 0; f < value.size(); ++f) out[f] = seconds > 0.0 ? value[f] / mesh.area[f] / seconds : 0.0;
  return out;
}

/// A mesh's facet tables under /meshes/<name>/ (docs/wear.md#outputs-of-a-run).
void write_mesh_tables(H5File& h5, const Mesh& mesh) {
  const std::string group = "/meshes/" + mesh.name + "/";
  std::vector<std::int32_t> ids(mesh.facets()), triangles;
  std::vector<Vec3> centroid(mesh.facets());
  for (std::size_t f = 0; f < mesh.facets(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    ids[f] = static_cast<std::int32_t>(f);
    centroid[f] = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    triangles.insert(triangles.end(), {t[0], t[1], t[2]});
  }
  h5.write(group + "facet", ids);
  h5.write(group + "plate", as_ints(mesh.plate));
  h5.write(group + "local_facet", local_facet_index(mesh));
  h5.write(group + "segment", as_ints(mesh.segment));
  h5.write(group + "row", as_ints(mesh.row));
  h5.write(group + "area", mesh.area);
  h5.write(group + "centroid", centroid);
  h5.write(group + "vertices", mesh.vertices);
  h5.write(group + "triangles", triangles, 3);
}

}  // namespace

/// One model's sums per mesh, its rotation snapshots and its attributes under /models/<name>/.
void WearOutput::write_model(H5File& h5, const Model& model, const FacetWear& wear, const Scene& scene) const {
  const std::string group = "/models/" + model.name;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    const std::string at = group + "/" + mesh.name + "/";
    h5.write(at + "value", wear.value[m]);
    h5.write(at + "value_per_area", per_area(wear.value[m], mesh, 1.0));
    h5.write(at + "rate", per_area(wear.value[m], mesh, wear.recorded));
    if (!wear.contacts.empty()) h5.write(at + "contacts", wear.contacts[m]);
    if (!wear.new_contacts.empty()) h5.write(at + "new_contacts", wear.new_contacts[m]);
    if (model.rotations.empty()) continue;
    std::vector<double> rates, ends, recorded;
    std::vector<std::int32_t> index;
    for (const Snapshot& s : model.rotations) {
      const std::vector<double> rate = per_area(s.value[m], mesh, s.recorded);
      rates.insert(rates.end(), rate.begin(), rate.end());
      ends.push_back(s.time);
      recorded.push_back(s.recorded);
      index.push_back(s.rotation);
    }
    h5.write(at + "rotations/rate", rates, mesh.facets());
    h5.write(at + "rotations/index", index);
    h5.write(at + "rotations/end_s", ends);
    h5.write(at + "rotations/recorded_s", recorded);
  }
  h5.set_attribute(group, "plugin", model.key);
  h5.set_attribute(group, "unit", wear.unit);
  h5.set_attribute(group, "rate_unit", wear_units(wear.unit).rate);
  h5.set_attribute(group, "record_from_s", wear.record_from);
  h5.set_attribute(group, "recorded_s", wear.recorded);
}

WearOutput::WearOutput(const Simulation& simulation, fs::path output_dir) : output_dir_(std::move(output_dir)) {
  for (const Mesh& mesh : simulation.scene().meshes)
    if (mesh.motion.omega != 0.0 && period_ == 0.0) period_ = 2.0 * std::numbers::pi / std::abs(mesh.motion.omega);
  std::map<std::string, int> of_type;
  const double start = simulation.scene().time, dt = simulation.step_context().dt;
  for (const auto& [key, plugin] : simulation.wear_models()) {
    const std::string type = key.substr(key.rfind('.') + 1);
    const int earlier = of_type[type]++;
    const double record_from = plugin->facet_wear().record_from;
    const int completed = period_ > 0.0 && start > record_from
                              ? static_cast<int>(std::floor((start - record_from + 0.5 * dt) / period_))
                              : 0;
    // two models of one type (e.g. with other meshes): archard, archard_2
    models_.push_back({key, earlier ? type + "_" + std::to_string(earlier + 1) : type, plugin, record_from, completed, {}});
  }
}

void WearOutput::after_step(const Simulation& simulation) {
  if (!(period_ > 0.0)) return;
  const double time = simulation.scene().time, dt = simulation.step_context().dt;
  bool taken = false;
  for (Model& model : models_) {
    const double next = model.record_from + period_ * static_cast<double>(model.completed + 1);
    if (time < next - 0.5 * dt) continue;
    const FacetWear wear = model.plugin->facet_wear();
    check_shape(model.key, simulation.scene(), wear.value, "values", false);
    model.rotations.push_back({++model.completed, time, wear.recorded, wear.value});
    taken = true;
  }
  if (taken) write(simulation);
}

PluginState WearOutput::save_state() const {
  PluginState state;
  for (const Model& model : models_) {
    std::vector<double>&index = state[model.name + ":rotation"], &end = state[model.name + ":end_s"],
    &recorded = state[model.name + ":recorded_s"], &value = state[model.name + ":value"];
    for (const Snapshot& s : model.rotations) {
      index.push_back(s.rotation);
      end.push_back(s.time);
      recorded.push_back(s.recorded);
      for (const std::vector<double>& mesh : s.value) value.insert(value.end(), mesh.begin(), mesh.end());
    }
  }
  return state;
}

void WearOutput::restore_state(const PluginState& state) {
  for (Model& model : models_) {
    const std::vector<double>& index = saved_values(state, model.name + ":rotation");
    const std::vector<double>& end = saved_values(state, model.name + ":end_s", index.size());
    const std::vector<double>& recorded = saved_values(state, model.name + ":recorded_s", index.size());
    const std::vector<std::vector<double>> shape = model.plugin->facet_wear().value;
    std::size_t per_snapshot = 0;
    for (const auto& mesh : shape) per_snapshot += mesh.size();
    const std::vector<double>& value = saved_values(state, model.name + ":value", index.size() * per_snapshot);
    model.rotations.clear();
    auto from = value.begin();
    for (std::size_t k = 0; k < index.size(); ++k) {
      Snapshot s{static_cast<int>(index[k]), end[k], recorded[k], shape};
      for (std::vector<double>& mesh : s.value) {
        std::copy_n(from, mesh.size(), mesh.begin());
        from += static_cast<std::ptrdiff_t>(mesh.size());
      }
      model.rotations.push_back(std::move(s));
    }
  }
}

void WearOutput::write(const Simulation& simulation) const {
  if (!active()) return;
  const Scene& scene = simulation.scene();
  std::vector<FacetWear> sums;
  for (const Model& model : models_) {
    sums.push_back(model.plugin->facet_wear());
    check_shape(model.key, scene, sums.back().value, "values", false);
    check_shape(model.key, scene, sums.back().contacts, "contact counts", true);
    check_shape(model.key, scene, sums.back().new_contacts, "new-contact counts", true);
  }
  write_atomically(output_dir_ / "wear.h5", [&](const fs::path& file) {
    H5File h5 = H5File::create(file);
    h5.set_attribute("/", "millsim_version", std::string(MILLSIM_VERSION));
    h5.set_attribute("/", "time_s", scene.time);
    h5.set_attribute("/", "rotation_period_s", period_);
    for (const Mesh& mesh : scene.meshes) write_mesh_tables(h5, mesh);
    for (std::size_t i = 0; i < models_.size(); ++i) write_model(h5, models_[i], sums[i], scene);
  });
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    std::vector<FacetField> fields;
    for (std::size_t i = 0; i < models_.size(); ++i) {
      const FacetWear& wear = sums[i];
      fields.push_back({models_[i].name + "_rate", per_area(wear.value[m], mesh, wear.recorded)});
      fields.push_back({models_[i].name + "_value", wear.value[m]});
      if (!wear.contacts.empty()) fields.push_back({models_[i].name + "_contacts", wear.contacts[m]});
      if (!wear.new_contacts.empty()) fields.push_back({models_[i].name + "_new_contacts", wear.new_contacts[m]});
    }
    write_atomically(output_dir_ / ("wear_" + mesh.name + ".vtp"),
                     [&](const fs::path& file) { write_vtp(mesh, file, Eigen::Isometry3d::Identity(), fields); });
  }
}

}  // namespace millsim
