#pragma once
/// Plugin interfaces and registration. A plugin is a shared library that exports one function,
/// `millsim_plugin_info`, with MILLSIM_PLUGIN(function). The kernel calls plugins on whole
/// batches (once per step), never once per contact.
#include <millsim/contacts.hpp>
#include <millsim/export.hpp>
#include <millsim/params.hpp>
#include <millsim/plate_surface.hpp>
#include <millsim/scene.hpp>

#include <boost/dll/alias.hpp>

#include <algorithm>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace millsim {

/// Bumped whenever an interface or PluginInfo changes; plugins built against another value are
/// refused at load time.
inline constexpr int plugin_api_version = 12;  // 12: volume_between and keep_volume beside PlateSurface (a smoother keeps the plate's metal; the study checks the volume after smoothing); 11: PluginInfo::optimised (whether the plugin was compiled with optimisation); 10: VerletDetector::facets_near per sphere instead of list_facets (facet rows listed again sphere by sphere), FacetRows, Plugin::needs_at (needs per step); 9: PluginArgs::resuming, recorders' states only in checkpoints; 8: Smoother::smooth(PlateSurface&); 7: WearModel::facet_wear instead of write, FacetWear; 6: PluginInfo without stub, kinds contact and wear, Needs::facet_shares and contact_kinematics, ContactList kinematics columns, TimestepData, ContactLaw::provides_kinematics, Plugin::save_state/restore_state; 5: PluginInfo::eigen_alignment, VerletDetector layout; 4: ContactList and VerletDetector layouts, TangentialSpring::bind; 3: sphere ids and reordering; 2: saved state, time origin, facet segments, VerletDetector

/// The kinds of plugin; each kind's name is also its scenario key (`detector`, `contact`, `wear`,
/// `recorders`' items) and its folder under plugins/.
enum class PluginKind { detector, contact, wear, smoother, recorder };
MILLSIM_API const char* to_string(PluginKind kind);
MILLSIM_API std::optional<PluginKind> plugin_kind_from_string(const std::string& text);
/// The kind an earlier spelling named ("contact_law", "wear_model"), if `text` is one.
MILLSIM_API std::optional<PluginKind> plugin_kind_from_old_spelling(const std::string& text);
MILLSIM_API const std::vector<PluginKind>& all_plugin_kinds();

/// What a plugin sees when it is created.
struct MILLSIM_API PluginArgs {
  const Params& params;              ///< its validated YAML block
  const Scene& scene;                ///< the scene as built from the scenario
  std::filesystem::path scenario_dir;  ///< relative file names resolve against this
  std::filesystem::path output_dir;    ///< where it may write (recorders)
  /// The run resumes in its own output folder from one of its checkpoints (`millsim run
  /// --resume`): a recorder opens its files without truncating them; restore_state() then gets
  /// the state it saved in that checkpoint and cuts its files back to what they held then.
  bool resuming = false;
};

/// What a step needs beyond forces; the kernel computes the extras only when some plugin asks.
struct MILLSIM_API Needs {
  bool energy = false;        ///< per-contact power terms and the energy ledger (docs/physics.md)
  bool facet_shares = false;  ///< the facets each facet contact involves, with their shares (ContactList::share_*)
  /// Per contact, from the contact law: relative velocity at the contact point, damper forces,
  /// clamped flag (ContactList's kinematics columns; docs/physics.md#contact-kinematics).
  bool contact_kinematics = false;
  Needs& operator|=(const Needs& other);
};

/// Sums of the power terms of docs/physics.md#power-and-energy-bookkeeping over all contacts (W), or their time integrals (J).
struct MILLSIM_API PowerTerms {
  double drive = 0.0;       ///< supplied by the kinematic bodies (rotation power); > 0 when driving
  double normal = 0.0;      ///< normal damping
  double tangential = 0.0;  ///< tangential, non-sliding contacts
  double sliding = 0.0;     ///< sliding contacts
  double clamp = 0.0;       ///< spring energy lost while the normal force is clamped to 0
  double dissipation() const { return normal + tangential + sliding + clamp; }
};

/// Energy bookkeeping of a run, kept by the kernel when some plugin needs energy.
struct MILLSIM_API EnergyLedger {
  PowerTerms power;                   ///< this step, W
  PowerTerms work;                    ///< integrals from the start of the run, J
  PowerTerms mesh_power, mesh_work;   ///< the part of `power` and `work` from sphere-facet contacts (drive 0: see mesh_drive)
  std::vector<double> mesh_drive;     ///< drive power per mesh, W
  std::vector<double> plane_drive;    ///< drive power per plane, W
  double kinetic = 0.0;               ///< of the spheres (translation and rotation), J
  double potential = 0.0;             ///< of the spheres in gravity, relative to the origin, J
};

/// Per-step information handed to plugins.
struct MILLSIM_API StepContext {
  double dt = 0.0;
  double time = 0.0;  ///< time at which forces are evaluated
  std::int64_t step = 0;
  Needs needs;
  const EnergyLedger* energy = nullptr;  ///< set when needs.energy
};

/// Named arrays a plugin keeps across a restart (its accumulators: sums per facet, counts, ...).
using PluginState = std::map<std::string, std::vector<double>>;

/// The saved array `name` of a plugin state, checked to hold `size` values (any size when
/// `size` is 0); throws InputError naming it otherwise (a state from another scene or version).
inline const std::vector<double>& saved_values(const PluginState& state, const std::string& name, std::size_t size = 0) {
  const auto it = state.find(name);
  if (it == state.end() || (size > 0 && it->second.size() != size))
    throw InputError("the saved state has no '" + name + "'" + (size > 0 ? " of " + std::to_string(size) + " values" : "") +
                     ": it was saved by another scene or millsim version");
  return it->second;
}

class MILLSIM_API Plugin {
 public:
  virtual ~Plugin();
  /// What this plugin needs computed at any step of the run.
  virtual Needs needs() const;
  /// What it needs at one step (time and dt as its plugins will get them; default: needs()): a
  /// plugin that reads the contact kinematics or facet shares only from some time on (a wear
  /// model's record_from) spares the steps before. Only what needs() asks for is honoured, and
  /// energy is kept from the start whenever needs() asks for it (the ledger integrates every step).
  virtual Needs needs_at(const StepContext& step) const;
  /// What it must get back to continue exactly when the run is continued from its saved state
  /// (docs/state.md); empty (the default): nothing. Saved with every state the run writes.
  virtual PluginState save_state() const;
  /// Gets back what save_state() returned, when a run continues from a state that holds it for
  /// this plugin (same kind, position and name in the scenario); not called otherwise.
  virtual void restore_state(const PluginState& state);
};

/// Finds the contacts of the current configuration.
class MILLSIM_API Detector : public Plugin {
 public:
  ~Detector() override;
  /// Fills `contacts` (cleared by the caller) with every touching pair, overlap > 0. Sphere
  /// pairs are listed with body a the sphere of the smaller id (pair_first in detection.hpp).
  virtual void detect(const Scene& scene, ContactList& contacts) = 0;
  /// Steps between reorderings of the spheres by position (0: never). The kernel reorders them
  /// at the start of every step whose number is a multiple of it, so that spheres near in space
  /// are near in memory and threads work on compact regions.
  virtual std::int64_t reorder_every() const { return 0; }
  /// Called after the kernel reordered the spheres: old index i is now new_index[i]. Whatever the
  /// detector keeps by sphere index must follow (or be rebuilt).
  virtual void spheres_reordered(const std::vector<std::uint32_t>& /*new_index*/) {}
};

/// Computes contact forces for a whole contact list.
class MILLSIM_API ContactLaw : public Plugin {
 public:
  ~ContactLaw() override;
  /// Registers the history columns the law keeps per contact.
  virtual void declare_history(ContactList& contacts) = 0;
  /// Fills force, torque_a and torque_b of every contact and updates its history; with
  /// step.needs.contact_kinematics also the contact list's kinematics columns (store_kinematics).
  virtual void compute(const Scene& scene, ContactList& contacts, const StepContext& step) = 0;
  /// Whether compute() fills the kinematics columns when asked: a run whose plugins need them
  /// with a law that does not is refused.
  virtual bool provides_kinematics() const { return false; }
};

/// A head-on impact of a sphere on another sphere or on a wall (facet or plane): what a contact
/// law's time-step data are computed for.
struct MILLSIM_API ImpactPair {
  int sphere_material = 0;  ///< Scene::materials index
  double sphere_mass = 0.0, sphere_radius = 0.0;
  bool wall = false;        ///< the other body is a facet or plane: immovable, flat
  int other_material = 0;   ///< the other sphere's or the wall's material
  double other_mass = 0.0, other_radius = 0.0;  ///< the other sphere's (unused for a wall)
  double impact_speed = 0.0;  ///< m/s, the normal approach speed
  double m_eff() const { return wall ? sphere_mass : sphere_mass * other_mass / (sphere_mass + other_mass); }
  double r_eff() const { return wall ? sphere_radius : sphere_radius * other_radius / (sphere_radius + other_radius); }
  double lighter_mass() const { return wall ? sphere_mass : std::min(sphere_mass, other_mass); }
};

/// A contact law's account of one impact (docs/physics.md#time-integration-and-time-step-rules).
struct MILLSIM_API ImpactTiming {
  double contact_time = 0.0;         ///< s, at the pair's impact speed
  double stability_bound = 0.0;      ///< s, the largest stable dt for this pair in a packed bed
  double nominal_restitution = 0.0;  ///< as the law's parameters state it (without the no-attraction clamp)
  double max_overlap = 0.0;          ///< m, at the impact speed
  /// The law's own figures behind these, for `millsim timestep` ("kn N/m", "cn N s/m", ...).
  std::vector<std::pair<std::string, double>> details;
};

/// The optional interface a contact law implements (besides ContactLaw) to give the time-step
/// advisor, `dt: auto` and `millsim timestep` its time-step data, computed by its own code.
class MILLSIM_API TimestepData {
 public:
  virtual ~TimestepData();
  virtual ImpactTiming impact_timing(const ImpactPair& pair) const = 0;
  /// Rebound over approach speed of the pair's head-on impact integrated with time step `dt` as a
  /// run integrates it (normal_impact_restitution in contact_law_kit.hpp), the contact beginning
  /// at `phase` (0..1) of a step.
  virtual double effective_restitution(const ImpactPair& pair, double dt, double phase) const = 0;
};

/// What a wear model has accumulated, per facet of every mesh of the scene: the application
/// writes it (wear.h5 and the liner's .vtp, docs/wear.md), at the end of a run and after every
/// full rotation of the recording window.
struct MILLSIM_API FacetWear {
  std::string unit = "J";     ///< of `value` (every measure is an energy; Archard's N m)
  double record_from = 0.0;   ///< s, when accumulation starts (absolute simulated time)
  double recorded = 0.0;      ///< s of simulated time accumulated so far
  std::vector<std::vector<double>> value;         ///< [mesh][facet], in `unit`
  std::vector<std::vector<double>> contacts;      ///< [mesh][facet] contact-steps while recording (may be empty)
  std::vector<std::vector<double>> new_contacts;  ///< [mesh][facet] contacts begun there while recording (may be empty)
};

/// Accumulates a wear measure per facet.
class MILLSIM_API WearModel : public Plugin {
 public:
  ~WearModel() override;
  /// Called once per step, after the forces, with the whole contact list.
  virtual void accumulate(const Scene& scene, const ContactList& contacts, const StepContext& step) = 0;
  /// The sums so far; the application writes them (the model writes no files itself).
  virtual FacetWear facet_wear() const = 0;
};

/// Smooths the master plate after a wear update (docs/wear-study.md), in place: it sees the
/// plate's vertices, triangles and periodic neighbourhood (rings across plate edges). It keeps the
/// plate's metal: it ends with keep_volume(plate, the plate as it got it) or keeps the volume by
/// construction; the study checks the removed volume against the losses after smoothing (within
/// 1 %) and stops otherwise. The study regularises the plate afterwards (twins averaged, lateral
/// vertices back on the end planes).
class MILLSIM_API Smoother : public Plugin {
 public:
  ~Smoother() override;
  virtual void smooth(PlateSurface& plate) = 0;
};

/// Writes data during a run. Called every step after integration; it decides itself whether
/// the step is one of its record times (so it can skip all work otherwise).
class MILLSIM_API Recorder : public Plugin {
 public:
  ~Recorder() override;
  virtual void record(const Scene& scene, const ContactList& contacts, const StepContext& step) = 0;
  /// Flushes and closes files; called once at the end of a run, also a failed one.
  virtual void finish();
};

#if defined(__OPTIMIZE__)
#define MILLSIM_PLUGIN_OPTIMISED true
#else
#define MILLSIM_PLUGIN_OPTIMISED false
#endif

/// What a plugin library declares about its plugin, filled with designated initialisers:
///   static const PluginInfo info{.kind = PluginKind::recorder, .name = "my_recorder",
///                                .summary = "...", .params = {...}, .create = &make_plugin<MyRecorder>};
/// `api_version` must stay the first member: the registry reads it before anything else.
struct MILLSIM_API PluginInfo {
  int api_version = plugin_api_version;
  PluginKind kind = PluginKind::recorder;
  std::string name;     ///< the name a scenario selects it by
  std::string summary;  ///< one line for `millsim plugins`
  ParamSpecs params;    ///< its YAML block's parameters
  std::unique_ptr<Plugin> (*create)(const PluginArgs& args) = nullptr;
  /// Optional checks across parameters (e.g. "give cn or restitution, not both") and against the
  /// scene (e.g. every material has values), run when the scenario is loaded so that
  /// `millsim check` reports them; add one diagnostic per problem.
  void (*check)(const Params& params, const Scene& scene, Diagnostics& diagnostics) = nullptr;
  /// Eigen's static alignment where the plugin was compiled: it follows the CPU flags (-march)
  /// and fixes the layout of Eigen's fixed-size types in the scene, which plugin and kernel must
  /// agree on.
  int eigen_alignment = EIGEN_MAX_STATIC_ALIGN_BYTES;
  /// Whether the plugin was compiled with optimisation, also from its own compile flags: the
  /// registry warns once when a run selects one that was not (a wear model built without a build
  /// type ran 37 times slower than in Release).
  bool optimised = MILLSIM_PLUGIN_OPTIMISED;
};

using PluginInfoFunction = const PluginInfo&();

/// The factory most plugins need: constructs T from the plugin arguments.
template <class T>
std::unique_ptr<Plugin> make_plugin(const PluginArgs& args) {
  return std::make_unique<T>(args);
}

}  // namespace millsim

/// Exports `function` (returning `const millsim::PluginInfo&`) as the plugin's registration symbol.
#define MILLSIM_PLUGIN(function) BOOST_DLL_ALIAS(function, millsim_plugin_info)
