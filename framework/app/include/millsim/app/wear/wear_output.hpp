#pragma once
/// The wear outputs of a run (docs/wear.md#outputs): every wear model's per-facet sums in wear.h5
/// and as cell data on each mesh in wear_<mesh>.vtp, written after every full rotation of a
/// model's recording window (a snapshot the convergence report reads) and at the end of the run.
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>
#include <millsim/simulation.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

class H5File;

class MILLSIM_API WearOutput {
 public:
  /// Nothing is written for a run without wear models (active() is false).
  WearOutput(const Simulation& simulation, std::filesystem::path output_dir);
  bool active() const { return !models_.empty(); }
  /// After each step: snapshots the models whose recording window has just completed a rotation
  /// of the scene's turning mesh, and then rewrites the files. A run continued from a saved state
  /// counts on from the rotations its window had completed before.
  void after_step(const Simulation& simulation);
  /// Writes wear.h5 and the .vtp files with the models' sums now.
  void write(const Simulation& simulation) const;
  /// The rotation snapshots this run has taken, for a checkpoint (SavedState::app "wear_output").
  PluginState save_state() const;
  /// Takes them back when the run resumes from a checkpoint; InputError if they do not fit.
  void restore_state(const PluginState& state);

 private:
  struct Snapshot {
    int rotation = 0;  ///< k: the window's k-th rotation ends here
    double time = 0.0, recorded = 0.0;
    std::vector<std::vector<double>> value;  ///< [mesh][facet]
  };
  struct Model {
    std::string key, name;  ///< plugin key (wear.<i>.<type>) and the group name in wear.h5
    const WearModel* plugin = nullptr;
    double record_from = 0.0;
    int completed = 0;  ///< rotations of the window completed (before this run too: a continued run)
    std::vector<Snapshot> rotations;  ///< those completed in this run
  };
  void write_model(H5File& h5, const Model& model, const FacetWear& wear, const Scene& scene) const;

  std::filesystem::path output_dir_;
  std::vector<Model> models_;
  double period_ = 0.0;  ///< s per rotation of the first turning mesh, 0 without one
};

}  // namespace millsim
