#include <millsim/geometry.hpp>
#include <millsim/simulation.hpp>
#include <millsim/state.hpp>
#include <millsim/verlet_detector.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

template <class T>
PluginPtr<T> create_plugin(const PluginRegistry& registry, const PluginSelection& selection, const Scenario& scenario,
                         const fs::path& output_dir) {
  const bool resuming = scenario.initial_state.has_value() && scenario.initial_state->resume;
  PluginArgs args{selection.params, scenario.scene, scenario.dir, output_dir, resuming};
  return registry.create<T>(selection.kind, selection.name, args);
}

/// A plugin's key in SavedState::plugins: its block path and name, e.g. "wear.0.impact_counter".
std::string plugin_key(const PluginSelection& selection) { return selection.path + "." + selection.name; }

double smallest_radius(const Spheres& s) { return s.r.empty() ? 0.0 : *std::min_element(s.r.begin(), s.r.end()); }

}  // namespace

Simulation::Simulation(Scenario& scenario, const PluginRegistry& registry, const fs::path& output_dir)
    : scenario_(scenario), output_dir_(output_dir) {
  if (!(scenario.time.dt > 0.0))
    throw InputError("time.dt: the scenario's time step is not set (a `dt: auto` must be resolved before the run)");
  if (scenario.initial_state && scenario.initial_state->resume)
    for (const auto& selection : scenario.recorders)
      if (!scenario.initial_state->plugins.count(plugin_key(selection)))
        throw InputError(scenario.initial_state->file.string() + ": recorder " + plugin_key(selection) +
                         " saved no state in the checkpoint (a recorder plugin without save_state), so it cannot "
                         "continue its files: run the scenario again from the start");
  detector_ = create_plugin<Detector>(registry, scenario.detector, scenario, output_dir);
  law_ = create_plugin<ContactLaw>(registry, scenario.contact_law, scenario, output_dir);
  for (const auto& selection : scenario.recorders)
    recorders_.push_back(create_plugin<Recorder>(registry, selection, scenario, output_dir));
  for (const auto& selection : scenario.wear_models)
    wear_models_.push_back(create_plugin<WearModel>(registry, selection, scenario, output_dir));
  keyed_plugins_ = {{plugin_key(scenario.detector), detector_.get()}, {plugin_key(scenario.contact_law), law_.get()}};
  for (std::size_t i = 0; i < recorders_.size(); ++i)
    keyed_plugins_.emplace_back(plugin_key(scenario.recorders[i]), recorders_[i].get());
  for (std::size_t i = 0; i < wear_models_.size(); ++i)
    keyed_plugins_.emplace_back(plugin_key(scenario.wear_models[i]), wear_models_[i].get());
  law_->declare_history(contacts_);
  law_->declare_history(previous_);
  context_.dt = scenario.time.dt;
  if (scenario.initial_state) adopt_state(*scenario.initial_state);
  context_.needs = detector_->needs();
  context_.needs |= law_->needs();
  for (const auto& r : recorders_) context_.needs |= r->needs();
  for (const auto& w : wear_models_) context_.needs |= w->needs();
  run_needs_ = context_.needs;
  if (context_.needs.energy) enable_energy();
  if (context_.needs.contact_kinematics && !law_->provides_kinematics())
    throw InputError("contact.type: the contact law '" + scenario.contact_law.name +
                     "' does not provide the contact kinematics that a plugin of this scenario needs "
                     "(ContactLaw::provides_kinematics); use a law that does, e.g. one of the built-in laws");
  for (ContactList* list : {&contacts_, &previous_}) {  // swapped every step: both carry the flags
    list->with_facet_shares = context_.needs.facet_shares;
    list->with_kinematics = context_.needs.contact_kinematics;
  }
  speed_limit_ = scenario.checks.max_speed > 0.0 ? scenario.checks.max_speed : plausible_speed_limit();
  smallest_radius_ = smallest_radius(scenario.scene.spheres);
}

void Simulation::enable_energy() {
  context_.needs.energy = true;
  run_needs_.energy = true;
  context_.energy = &ledger_;
  ledger_.mesh_drive.assign(scenario_.scene.meshes.size(), 0.0);
  ledger_.plane_drive.assign(scenario_.scene.planes.size(), 0.0);
  account_sphere_energy();  // so that a record at t = 0 has the initial energies
}

void Simulation::account_sphere_energy() {
  const Scene& scene = scenario_.scene;
  const Spheres& s = scene.spheres;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  const std::int64_t chunks = (n + energy_chunk - 1) / energy_chunk;
  chunk_sphere_energy_.assign(2 * static_cast<std::size_t>(chunks), 0.0);  // kinetic, potential per chunk
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    double kinetic = 0.0, potential = 0.0;
    for (std::int64_t i = chunk * energy_chunk; i < std::min(n, (chunk + 1) * energy_chunk); ++i) {
      kinetic += 0.5 * (s.m[i] * s.v[i].squaredNorm() + s.inertia[i] * s.w[i].squaredNorm());
      potential -= s.m[i] * scene.gravity.dot(s.x[i]);
    }
    chunk_sphere_energy_[2 * chunk] = kinetic;
    chunk_sphere_energy_[2 * chunk + 1] = potential;
  }
  ledger_.kinetic = 0.0;
  ledger_.potential = 0.0;
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    ledger_.kinetic += chunk_sphere_energy_[2 * chunk];
    ledger_.potential += chunk_sphere_energy_[2 * chunk + 1];
  }
}

Simulation::~Simulation() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; finish() was already called on the normal path.
  }
}

void Simulation::compute_forces() {
  Scene& scene = scenario_.scene;
  context_.time = scene.time;
  context_.step = scene.step;
  const std::int64_t every = detector_->reorder_every();
  if (every > 0 && scene.step % every == 0) reorder_spheres();
  std::swap(previous_, contacts_);
  contacts_.clear();
  update_step_needs();
  detector_->detect(scene, contacts_);
  contacts_.keep_headroom();
  phase_done(phase_detect);
  check_overlaps();
  phase_done(phase_checks);
  contacts_.prepare_results();
  contacts_.carry_history_from(previous_, scratch_);
  phase_done(phase_history);
  law_->compute(scene, contacts_, context_);
  phase_done(phase_law);
  gather_forces();
  phase_done(phase_gather);
  for (auto& wear : wear_models_) wear->accumulate(scene, contacts_, context_);
  phase_done(phase_wear);
}

/// What this step needs: what the plugins ask for at this step's time, of what they asked for
/// the run; energy throughout when asked for at all. The contact list follows (its kinematics
/// columns and facet shares are filled only on steps that need them).
void Simulation::update_step_needs() {
  Needs now = detector_->needs_at(context_);
  now |= law_->needs_at(context_);
  for (const auto& r : recorders_) now |= r->needs_at(context_);
  for (const auto& w : wear_models_) now |= w->needs_at(context_);
  context_.needs.energy = run_needs_.energy;
  context_.needs.facet_shares = now.facet_shares && run_needs_.facet_shares;
  context_.needs.contact_kinematics = now.contact_kinematics && run_needs_.contact_kinematics;
  contacts_.with_facet_shares = context_.needs.facet_shares;
  contacts_.with_kinematics = context_.needs.contact_kinematics;
}

/// The spheres in Morton order of cells two radii wide, so that neighbours in space are
/// neighbours in memory and the threads' index ranges are compact regions. At fixed step numbers
/// only (every multiple of the detector's reorder_every): a run continued from a saved state
/// reorders at the same steps as the run that saved it.
void Simulation::reorder_spheres() {
  Spheres& s = scenario_.scene.spheres;
  if (s.size() < 2) return;
  const double cell = 2.0 * *std::max_element(s.r.begin(), s.r.end());
  morton_order(s, cell, morton_keys_, sphere_order_);
  inverse_permutation(sphere_order_, new_index_);
  s.permute(sphere_order_, spheres_scratch_);
  contacts_.renumber_spheres(new_index_);
  detector_->spheres_reordered(new_index_);
}

const std::vector<std::string>& Simulation::phase_names() {
  // in the order of the Phase enum: the array has phase_count entries
  static constexpr std::array<const char*, phase_count> in_enum_order = {
      "detect", "checks", "history", "law", "gather", "wear", "integrate", "energy", "record"};
  static_assert(in_enum_order.back() != nullptr, "a phase without a name");  // too many names would not compile
  static const std::vector<std::string> names(in_enum_order.begin(), in_enum_order.end());
  return names;
}

void Simulation::phase_done(int phase) {
  const auto now = std::chrono::steady_clock::now();
  phase_seconds_[phase] += std::chrono::duration<double>(now - phase_start_).count();
  phase_start_ = now;
}

void Simulation::gather_forces() {
  Spheres& s = scenario_.scene.spheres;
  const ContactList& c = contacts_;
  const int n = static_cast<int>(s.size());
  const std::size_t m = c.size();
  // Each sphere adds its contacts' forces in contact order (-force as body a, +force as body b)
  // whichever thread owns it, so the sums are the same for any thread count, with no atomics and
  // no sort: every thread reads the whole (small) identity columns and adds into its own spheres.
  const int threads = static_cast<std::int64_t>(m) > parallel_contacts ? omp_get_max_threads() : 1;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), count = omp_get_num_threads();
    const int low = equal_range_begin(n, t, count);
    const unsigned width = static_cast<unsigned>(equal_range_begin(n, t + 1, count) - low);
    auto owned = [&](int i) { return static_cast<unsigned>(i - low) < width; };
    for (int i = low; i < low + static_cast<int>(width); ++i) {
      s.f[i].setZero();
      s.torque[i].setZero();
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (owned(c.a[k])) {
        s.f[c.a[k]] -= c.force[k];
        s.torque[c.a[k]] += c.torque_a[k];
      }
      if (c.kind[k] == ContactKind::sphere_sphere && owned(c.b[k])) {
        s.f[c.b[k]] += c.force[k];
        s.torque[c.b[k]] += c.torque_b[k];
      }
    }
  }
}

namespace {

/// The columns and sphere arrays the energy pass reads, their addresses taken once per pass and
/// the rebooking inlined (as a member function it was a call per contact that reached every
/// array through the simulation's scene and contact list again).
struct TangentialRebooking {
  const ContactKind* kind;
  const std::uint8_t* sliding;
  const int *a, *b;
  const Vec3 *normal, *force, *point, *shift;
  double *power_tangential, *power_sliding;
  const Vec3 *v, *w, *x_before;

  /// The law books F_t . v_t with the velocities of the half step before the forces' time; the
  /// work F_t does over the step is F_t . (v_t before + v_t after) / 2, the leapfrog's velocity
  /// at the forces' time. Booked so, the artificial power of a mill falls as dt^2 instead of dt.
  /// Contact k's row is rebooked so, once the kick has given the velocities after;
  /// `boundary_velocity` is a facet's or plane's velocity at the contact point (unused for pairs).
  MILLSIM_HOT_INLINE void rebook(std::size_t k, const Vec3& boundary_velocity) const {
    double& booked = sliding[k] ? power_sliding[k] : power_tangential[k];
    const Vec3& n = normal[k];
    const Vec3 tangential_force = force[k] - n.dot(force[k]) * n;
    if (tangential_force.isZero(0.0)) return;
    const int i = a[k];
    Vec3 velocity = v[i] + w[i].cross(point[k] - x_before[i]);
    if (kind[k] == ContactKind::sphere_sphere) {
      const int j = b[k];
      velocity -= v[j] + w[j].cross(point[k] - (x_before[j] + shift[k]));
    } else {
      velocity -= boundary_velocity;
    }
    const Vec3 v_t_after = velocity - n.dot(velocity) * n;
    booked = 0.5 * (booked + tangential_force.dot(v_t_after));
  }
};

/// The chunks' partial sums added in chunk order, the same sums for any thread count: the
/// ledger's powers and drive per boundary, and the step's work.
void sum_energy_chunks(const std::vector<PowerTerms>& chunk_power, const std::vector<double>& chunk_drive,
                       std::size_t meshes, std::size_t planes, double dt, EnergyLedger& ledger) {
  const auto chunks = static_cast<std::int64_t>(chunk_power.size() / 2);
  PowerTerms p, on_meshes;
  std::fill(ledger.mesh_drive.begin(), ledger.mesh_drive.end(), 0.0);
  std::fill(ledger.plane_drive.begin(), ledger.plane_drive.end(), 0.0);
  auto add = [](PowerTerms& to, const PowerTerms& q) {
    to.normal += q.normal;
    to.tangential += q.tangential;
    to.sliding += q.sliding;
    to.clamp += q.clamp;
  };
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    add(p, chunk_power[2 * chunk]);
    add(on_meshes, chunk_power[2 * chunk + 1]);
    const double* drive = chunk_drive.data() + chunk * (meshes + planes);
    for (std::size_t b = 0; b < meshes; ++b) ledger.mesh_drive[b] += drive[b];
    for (std::size_t b = 0; b < planes; ++b) ledger.plane_drive[b] += drive[meshes + b];
  }
  for (double d : ledger.mesh_drive) p.drive += d;
  for (double d : ledger.plane_drive) p.drive += d;
  add(p, on_meshes);  // the other contacts' sums first, then the meshes': one order for any thread count
  ledger.power = p;
  ledger.mesh_power = on_meshes;
  auto integrate = [dt](PowerTerms& work, const PowerTerms& power) {
    work.drive += power.drive * dt;
    work.normal += power.normal * dt;
    work.tangential += power.tangential * dt;
    work.sliding += power.sliding * dt;
    work.clamp += power.clamp * dt;
  };
  integrate(ledger.work, p);
  integrate(ledger.mesh_work, on_meshes);
}

}  // namespace

void Simulation::account_energy() {
  const Scene& scene = scenario_.scene;
  ContactList& contacts = contacts_;
  const ContactList& c = contacts;  // rebooking rewrites a row's tangential power before it is summed
  const Spheres& s = scene.spheres;
  const TangentialRebooking rebooking{c.kind.data(),
                                      c.sliding.data(),
                                      c.a.data(),
                                      c.b.data(),
                                      c.normal.data(),
                                      c.force.data(),
                                      c.point.data(),
                                      c.shift.data(),
                                      contacts.power_tangential.data(),
                                      contacts.power_sliding.data(),
                                      s.v.data(),
                                      s.w.data(),
                                      x_before_.data()};
  const std::size_t meshes = scene.meshes.size(), planes = scene.planes.size();
  // partial sums over fixed chunks of contacts, added in chunk order: the same sums for any
  // thread count
  const std::int64_t m = static_cast<std::int64_t>(c.size());
  const std::int64_t chunks = (m + energy_chunk - 1) / energy_chunk;
  const double force_time = context_.time;  // the forces' time: the integrator has moved the scene on
  chunk_power_.assign(2 * static_cast<std::size_t>(chunks), PowerTerms{});  // all contacts, then sphere-facet ones
  chunk_drive_.assign(static_cast<std::size_t>(chunks) * (meshes + planes), 0.0);
#pragma omp parallel for schedule(static) if (m > parallel_contacts)
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    PowerTerms& p = chunk_power_[2 * chunk];
    PowerTerms& on_meshes = chunk_power_[2 * chunk + 1];
    double* drive = chunk_drive_.data() + chunk * (meshes + planes);
    for (std::int64_t k = chunk * energy_chunk; k < std::min(m, (chunk + 1) * energy_chunk); ++k) {
      // Drive power: the work rate of the ball's contact force on the moving boundary's velocity.
      Vec3 boundary_velocity = Vec3::Zero();
      if (c.kind[k] == ContactKind::sphere_facet) {
        boundary_velocity = scene.meshes[c.body[k]].motion.velocity_at(c.point[k] - c.shift[k], force_time);
        drive[c.body[k]] -= c.force[k].dot(boundary_velocity);
      } else if (c.kind[k] == ContactKind::sphere_plane) {
        boundary_velocity = scene.planes[c.b[k]].motion.velocity_at(c.point[k], force_time);
        drive[meshes + c.b[k]] -= c.force[k].dot(boundary_velocity);
      }
      rebooking.rebook(static_cast<std::size_t>(k), boundary_velocity);
      PowerTerms& sums = c.kind[k] == ContactKind::sphere_facet ? on_meshes : p;
      sums.normal += c.power_normal[k];
      sums.tangential += c.power_tangential[k];
      sums.sliding += c.power_sliding[k];
      sums.clamp += c.power_clamp[k];
    }
  }
  sum_energy_chunks(chunk_power_, chunk_drive_, meshes, planes, context_.dt, ledger_);
  account_sphere_energy();
}

void Simulation::integrate() {
  Scene& scene = scenario_.scene;
  Spheres& s = scene.spheres;
  const double dt = context_.dt;
  // The scenario gives v(0); the first kick is half a step, to v(dt/2). Later kicks are full.
  const double kick = staggered_ ? dt : 0.5 * dt;
  staggered_ = true;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  const Vec3 g = scene.gravity;
  const Periodicity periodic = scene.periodic;
  const bool keep_x = context_.needs.energy;  // the energy bookkeeping needs the forces' positions
  if (keep_x) x_before_.resize(s.size());
  // check_state()'s scan for the first suspect sphere is done here, while the sphere is at hand
  const double fastest = fastest_plausible_speed(), fastest2 = fastest * fastest;
  std::int64_t first = n;
#pragma omp parallel for reduction(min : first) schedule(static) if (n > 4096)
  for (std::int64_t i = 0; i < n; ++i) {
    if (keep_x) x_before_[i] = s.x[i];
    const double per_mass = kick / s.m[i], per_inertia = kick / s.inertia[i];  // two divisions, not six
    s.v[i] += s.f[i] * per_mass + g * kick;
    s.w[i] += s.torque[i] * per_inertia;
    s.x[i] += s.v[i] * dt;
    if (periodic.enabled())
      s.x[i][periodic.axis] = wrap_periodic(s.x[i][periodic.axis], periodic.low, periodic.length());
    if (!(s.v[i].squaredNorm() <= fastest2 && s.x[i].allFinite() && s.w[i].allFinite())) first = std::min(first, i);
  }
  first_suspect_ = first;
  scene.time = scene.time_origin + static_cast<double>(scene.step + 1 - scene.step_origin) * dt;  // no drift
  scene.step += 1;
}

void Simulation::step() {
  phase_start_ = std::chrono::steady_clock::now();
  compute_forces();
  contact_sum_ += static_cast<double>(contacts_.size());
  ++steps_taken_;
  integrate();
  phase_done(phase_integrate);
  if (context_.needs.energy) account_energy();
  phase_done(phase_energy);
  check_state();
  phase_done(phase_checks);
  context_.time = scenario_.scene.time;
  context_.step = scenario_.scene.step;
  for (auto& recorder : recorders_) recorder->record(scenario_.scene, contacts_, context_);
  phase_done(phase_record);
}

void Simulation::run(std::int64_t steps, const std::function<void(std::int64_t)>& progress) {
  if (!started_) {
    started_ = true;
    context_.time = scenario_.scene.time;
    context_.step = scenario_.scene.step;
    if (!resuming_)  // a resumed run's recorders took this record before its checkpoint
      for (auto& recorder : recorders_) recorder->record(scenario_.scene, contacts_, context_);
  }
  for (std::int64_t k = 0; k < steps; ++k) {
    step();
    if (progress) progress(k + 1);
  }
}

std::vector<std::pair<std::string, const WearModel*>> Simulation::wear_models() const {
  std::vector<std::pair<std::string, const WearModel*>> models;
  for (std::size_t i = 0; i < wear_models_.size(); ++i)
    models.emplace_back(plugin_key(scenario_.wear_models[i]), wear_models_[i].get());
  return models;
}

void Simulation::finish() {
  if (finished_) return;
  finished_ = true;
  for (auto& recorder : recorders_) recorder->finish();
}

}  // namespace millsim
