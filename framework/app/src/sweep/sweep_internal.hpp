#pragma once
// What the sweep's reading, running, Slurm and report parts share (not installed).
#include <millsim/app/run/exit_code.hpp>
#include <millsim/app/run/provenance.hpp>
#include <millsim/app/sweep/sweep.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace millsim::sweep_detail {

/// The overrides a variant runs with: the sweep's `set:`, the continuation's state and end time
/// (when `state` is given), then the variant's own values; with their sources.
struct VariantInputs {
  std::vector<std::string> overrides, sources;
  double window_from_s = NAN;  ///< the continuation's averaging window start
};
VariantInputs variant_inputs(const Sweep& sweep, const SweepVariant& variant, const std::filesystem::path& state);

inline std::filesystem::path variant_dir(const std::filesystem::path& out, const std::string& name) {
  return out / "variants" / name;
}

/// The continued base's final state, or empty when it has not run (or the sweep continues none).
std::filesystem::path finished_state(const Sweep& sweep, PluginRegistry& registry);

/// Whether the variant finished before with the inputs it would read now (its fingerprint); for
/// one that finished with others, why it runs again (a library or its inputs changed) in
/// `rerun_reason` when given.
bool variant_finished(const Sweep& sweep, const std::filesystem::path& out, const SweepVariant& variant,
                      const std::filesystem::path& state, PluginRegistry& registry, std::string* rerun_reason = nullptr);

/// Writes sweep_info.yaml: what `millsim report` needs to report the folder without the sweep file.
void write_sweep_info(const Sweep& sweep, const std::filesystem::path& out, const std::filesystem::path& state);

/// Where a sweep's messages go (options.log, or nowhere).
std::ostream& sink(const SweepOptions& options);

/// How a variant's run ended, as its variant.json records it.
struct Outcome {
  ExitCode exit_code = ExitCode::ok;
  std::string message;
  bool running = false;  ///< the record a variant starts with: no exit code yet
};

/// A variant's inputs and libraries as one hash, with the libraries (so that a rerun can say
/// which one changed).
struct VariantFingerprint {
  std::string hex;
  std::vector<LibraryHash> libraries;
};

/// Writes the variant's variant.json: status (running, ok, interrupted, failed), exit code,
/// message, fingerprint and libraries, wall time, threads, version and its values.
void write_variant_record(const std::filesystem::path& dir, const SweepVariant& v, const VariantFingerprint& fingerprint,
                          const Outcome& o, double wall_s, int threads);

/// A variant folder's variant.json (or variant.previous.json), or a null node.
YAML::Node previous_record(const std::filesystem::path& dir);

}  // namespace millsim::sweep_detail
