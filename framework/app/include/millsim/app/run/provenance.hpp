#pragma once
/// What computed a run: the content hash of every library whose code made its numbers (millsim's
/// own three and the library of each plugin the scenario selects) and the plugin API version.
/// Runs record it in run.yaml; sweeps, studies and --resume compare it with what would compute
/// the run now, so that a rebuilt plugin or millsim never leaves an old result standing
/// (docs/state.md#what-computed-a-run).
#include <millsim/app/report/text.hpp>
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

class PluginRegistry;
struct Scenario;

/// 64-bit FNV-1a: a change detector for inputs and libraries, not a cryptographic hash.
struct MILLSIM_API Fingerprint {
  std::uint64_t h = 14695981039346656037ull;
  void add(const std::string& bytes);
  /// The file's name and its bytes.
  void add_file(const std::filesystem::path& file);
  std::string hex() const;
};

/// The FNV-1a hash of a file's bytes, in hex; read once per process for a file whose size and
/// modification time have not changed (a sweep fingerprints many variants on the same libraries).
MILLSIM_API std::string file_hash(const std::filesystem::path& file);

struct MILLSIM_API LibraryHash {
  std::string role;  ///< "libmillsim", "libmillsim_io", "libmillsim_app", or "<kind> <name>" for a plugin
  std::filesystem::path path;
  std::string hash;
};

/// The libraries that compute a run of `scenario`: millsim's own, then the library of each
/// plugin it selects (detector, contact law, wear models, recorders), in that order.
MILLSIM_API std::vector<LibraryHash> scenario_libraries(const Scenario& scenario, const PluginRegistry& registry);

/// The library of one plugin (a study's smoother, say).
MILLSIM_API LibraryHash plugin_library(const PluginRegistry& registry, PluginKind kind, const std::string& name);

/// Adds the plugin API version and every library's role and hash (not its path: a moved build
/// tree computes the same numbers).
MILLSIM_API void add_libraries(Fingerprint& f, const std::vector<LibraryHash>& libraries);

/// `libraries:` as run.yaml and variant.json write it: a map of role to {path, hash}, with the
/// plugin API version beside it.
MILLSIM_API YAML::Node libraries_node(const std::vector<LibraryHash>& libraries);

/// The same map in JSON (variant.json, step.json).
MILLSIM_API std::string libraries_json(const std::vector<LibraryHash>& libraries);

/// What differs between a recorded `libraries` map and the libraries now, one line each
/// ("wear impact_power: rebuilt (/path/lib.so)", "...: not used before"); empty when the same.
/// A record without the map (a run of an older millsim) gives one line saying so.
MILLSIM_API std::vector<std::string> library_changes(const YAML::Node& recorded, const std::vector<LibraryHash>& now);

/// Why a run is made again, from library_changes' lines: "a library that computes it has changed
/// (wear impact_power: rebuilt (PATH))".
MILLSIM_API std::string library_change_text(const std::vector<std::string>& changes);

}  // namespace millsim
