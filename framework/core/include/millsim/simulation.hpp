#pragma once
/// The time loop: detect contacts, carry history, compute forces, integrate, record.
#include <millsim/contacts.hpp>
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// Steps a scenario's scene with its plugins. One object is one run.
class MILLSIM_API Simulation {
 public:
  Simulation(Scenario& scenario, const PluginRegistry& registry,
             const std::filesystem::path& output_dir);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one step of dt. Throws NumericalError when the state becomes invalid.
  void step();
  /// Steps until `steps` steps are done; `progress` (may be empty) is called now and then.
  void run(std::int64_t steps, const std::function<void(std::int64_t done)>& progress = {});
  /// Closes recorders; safe to call after a failure.
  void finish();

  Scene& scene() { return scenario_.scene; }
  const Scene& scene() const { return scenario_.scene; }
  const ContactList& contacts() const { return contacts_; }
  /// Mean number of contacts over the steps taken so far.
  double mean_contacts() const { return steps_taken_ ? contact_sum_ / static_cast<double>(steps_taken_) : 0.0; }
  const StepContext& step_context() const { return context_; }
  /// The wear models, in scenario order, with their keys (`wear.<i>.<name>`, as in saved states).
  std::vector<std::pair<std::string, const WearModel*>> wear_models() const;
  /// The phases of a step, in order, and the wall time each has taken over the steps so far.
  static const std::vector<std::string>& phase_names();
  const std::vector<double>& phase_seconds() const { return phase_seconds_; }
  /// Energy bookkeeping (meaningful when some plugin needs energy, or after enable_energy()).
  const EnergyLedger& energy() const { return ledger_; }
  /// Turns on the energy bookkeeping even if no plugin asks for it (tests, tools).
  void enable_energy();
  /// The state that continues this run exactly (docs/state.md): header and contacts; the
  /// spheres are the scene's. A checkpoint (docs/reliability.md) adds what resuming this run in
  /// its own folder needs: the recorders' states and the energy integrals.
  SavedState saved_state(bool checkpoint = false) const;
  /// Goes back (or forward) to a state saved from this scene, whose spheres have already replaced
  /// the scene's (the state file reader does that); `ids_before` are the sphere ids in memory order
  /// before, so that the detector follows a state saved in another order.
  void adopt_state(const SavedState& state, const std::vector<int>& ids_before);
  /// Keys of plugin states in the adopted state that no plugin of this run took (SavedState::plugins).
  const std::vector<std::string>& ignored_plugin_states() const { return ignored_plugin_states_; }

 private:
  void adopt_state(const SavedState& state);
  void compute_forces();
  void update_step_needs();
  void reorder_spheres();
  void gather_forces();
  void account_energy();
  void account_sphere_energy();
  void integrate();
  void check_state() const;
  double fastest_plausible_speed() const;
  void check_overlaps() const;
  [[noreturn]] void fail(const std::string& what, const std::string& cause) const;
  double plausible_speed_limit() const;

  Scenario& scenario_;
  PluginPtr<Detector> detector_;
  PluginPtr<ContactLaw> law_;
  std::vector<PluginPtr<Recorder>> recorders_;
  std::vector<PluginPtr<WearModel>> wear_models_;
  std::vector<std::pair<std::string, Plugin*>> keyed_plugins_;  ///< every plugin by its SavedState::plugins key
  std::vector<std::string> ignored_plugin_states_;
  ContactList contacts_;
  ContactList previous_;
  std::vector<std::uint32_t> scratch_;
  // reordering by position, kept for their capacity
  std::vector<std::pair<std::uint64_t, std::uint32_t>> morton_keys_;
  std::vector<std::uint32_t> sphere_order_, new_index_;
  Spheres spheres_scratch_;
  static constexpr std::int64_t energy_chunk = 2048;  ///< fixed: sums independent of the thread count
  std::vector<PowerTerms> chunk_power_;
  std::vector<Vec3> x_before_;  ///< positions at the forces' time, while energy is booked
  std::vector<double> chunk_drive_, chunk_sphere_energy_;
  StepContext context_;  ///< needs: this step's (update_step_needs)
  Needs run_needs_;      ///< what the plugins may need at any step of the run
  EnergyLedger ledger_;
  std::filesystem::path output_dir_;
  bool finished_ = false;
  bool started_ = false;
  bool resuming_ = false;  ///< adopted a checkpoint of this run: the start's record was taken before
  double contact_sum_ = 0.0;
  std::int64_t steps_taken_ = 0;
  bool staggered_ = false;  ///< velocities are at half steps (false until the first kick)
  double speed_limit_ = 0.0;
  double smallest_radius_ = 0.0;
  std::int64_t first_suspect_ = std::numeric_limits<std::int64_t>::max();  ///< from integrate(), for check_state()
  enum Phase { phase_detect, phase_checks, phase_history, phase_law, phase_gather, phase_wear, phase_integrate,
               phase_energy, phase_record, phase_count };
  std::vector<double> phase_seconds_ = std::vector<double>(phase_count, 0.0);  ///< per phase_names() entry
  std::chrono::steady_clock::time_point phase_start_;
  void phase_done(int phase);  ///< books the time since the previous phase ended to `phase`
};

}  // namespace millsim
