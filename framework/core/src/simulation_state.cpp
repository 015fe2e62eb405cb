// A simulation's saved state: taking one up (a checkpoint, a continued run's initial state) and
// writing one (docs/state.md).
#include <millsim/simulation.hpp>
#include <millsim/state.hpp>
#include <millsim/verlet_detector.hpp>

#include <algorithm>

namespace millsim {

namespace fs = std::filesystem;

namespace {

/// A recorder's state describes its output files: only a resume in the same folder takes it.
bool is_recorder_key(const std::string& key) { return key.rfind("recorders.", 0) == 0; }

std::vector<double> work_values(const EnergyLedger& e) {
  std::vector<double> values;
  for (const PowerTerms* w : {&e.work, &e.mesh_work}) values.insert(values.end(), {w->drive, w->normal, w->tangential, w->sliding, w->clamp});
  return values;
}

void set_work(EnergyLedger& e, const std::vector<double>& values, const fs::path& file) {
  if (values.size() != 10) throw InputError(file.string() + ": /energy_work holds " + std::to_string(values.size()) + " values, not 10");
  std::size_t k = 0;
  for (PowerTerms* w : {&e.work, &e.mesh_work}) {
    w->drive = values[k++], w->normal = values[k++], w->tangential = values[k++];
    w->sliding = values[k++], w->clamp = values[k++];
  }
}


double smallest_radius(const Spheres& s) { return s.r.empty() ? 0.0 : *std::min_element(s.r.begin(), s.r.end()); }

}  // namespace

void Simulation::adopt_state(const SavedState& state, const std::vector<int>& ids_before) {
  adopt_state(state);
  smallest_radius_ = smallest_radius(scenario_.scene.spheres);  // the state brings its own radii
  // the state may have its spheres in another memory order than the detector's lists
  const Spheres& s = scenario_.scene.spheres;
  if (s.id == ids_before) return;
  const std::vector<std::uint32_t> by_id = s.indices_by_id();
  new_index_.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) new_index_[i] = by_id[ids_before[i]];
  detector_->spheres_reordered(new_index_);
}

void Simulation::adopt_state(const SavedState& state) {
  staggered_ = state.header.staggered;
  Scene& scene = scenario_.scene;
  // with the saved run's dt its clock continues as it was (the same rounding: an exact
  // continuation); with another dt the new clock starts at the saved time
  const bool same_dt = state.header.dt == context_.dt;
  scene.time_origin = same_dt ? state.header.time_origin : state.header.time;
  scene.step_origin = same_dt ? state.header.step_origin : state.header.step;
  ignored_plugin_states_.clear();
  resuming_ = state.resume;
  if (state.resume) set_work(ledger_, state.energy_work, state.file);
  for (const auto& [key, saved] : state.plugins) {
    if (!state.keep_plugin_states) break;
    if (is_recorder_key(key) && !state.resume) continue;
    const auto taker = std::find_if(keyed_plugins_.begin(), keyed_plugins_.end(), [&wanted = key](const auto& p) { return p.first == wanted; });
    if (taker == keyed_plugins_.end()) ignored_plugin_states_.push_back(key);
    else taker->second->restore_state(saved);
  }
  contacts_.clear();
  if (!state.keep_contact_history) return;
  const ContactList& saved = state.contacts;
  for (const std::string& name : saved.history_names())
    if (contacts_.history_column(name) < 0)
      throw InputError(state.file.string() + ": the state's contacts have history '" + name + "', which the contact "
                       "law '" + scenario_.contact_law.name + "' does not keep: it was saved with another law (set "
                       "initial_state.contact_history: drop to start the contacts afresh)");
  for (std::size_t k = 0; k < saved.size(); ++k)
    contacts_.add(saved.kind[k], saved.a[k], saved.b[k], saved.body[k], saved.normal[k], 0.0, Vec3::Zero());
  contacts_.facet_identity_per_mesh = saved.facet_identity_per_mesh;
  for (std::size_t h = 0; h < contacts_.history_names().size(); ++h) {
    const int from = saved.history_column(contacts_.history_names()[h]);
    if (from < 0)
      throw InputError(state.file.string() + ": the state's contacts have no history '" + contacts_.history_names()[h] +
                       "', which the contact law '" + scenario_.contact_law.name + "' needs: it was saved with "
                       "another law (set initial_state.contact_history: drop to start the contacts afresh)");
    contacts_.history(static_cast<int>(h)) = saved.history(from);
  }
}

SavedState Simulation::saved_state(bool checkpoint) const {
  const Scene& scene = scenario_.scene;
  SavedState state;
  state.header = {scenario_.name, scene.time, scene.step, context_.dt, staggered_, scene.time_origin, scene.step_origin};
  state.contacts = contacts_;
  for (const auto& [key, plugin] : keyed_plugins_)
    if (checkpoint || !is_recorder_key(key))
      if (PluginState saved = plugin->save_state(); !saved.empty()) state.plugins.emplace(key, std::move(saved));
  if (checkpoint) state.energy_work = work_values(ledger_);
  return state;
}


}  // namespace millsim
