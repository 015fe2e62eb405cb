#pragma once
/// Reading a YAML scenario into a Scenario (docs/scenarios.md): overrides, validation of every
/// block against its schema and the selected plugins' own, bodies and mills built, `dt: auto`
/// resolved.
#include <millsim/error.hpp>
#include <millsim/export.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace millsim {

/// Parses a YAML file; a syntax error becomes an InputError with file:line:col, and so does a
/// tree beyond check_yaml_limits.
MILLSIM_API YAML::Node load_yaml_file(const std::filesystem::path& file);

/// Throws InputError (naming `where`) for YAML nested deeper than 64 levels or holding more than
/// a million nodes once its aliases are expanded: limits no scenario comes near, checked before
/// anything recursive walks the tree.
MILLSIM_API void check_yaml_limits(const YAML::Node& root, const std::string& where);

/// The scalar at `map[key]`, or none when `map` is not a map or the key is missing or not a
/// scalar. A const lookup of a missing key gives yaml-cpp's invalid node, which throws when asked
/// its type: this asks in the safe order.
MILLSIM_API std::optional<std::string> scalar_at(const YAML::Node& map, const std::string& key);

/// Applies "a.b.c=value" overrides (value parsed as YAML; numeric parts index sequences).
/// Records each overridden path in `context` so messages can point at the command line, or at
/// `sources[i]` where given (a sweep file's "file:line:col (variant ...)").
MILLSIM_API void apply_overrides(YAML::Node root, const std::vector<std::string>& overrides,
                                 YamlContext& context, const std::vector<std::string>& sources = {});

/// Reads, overrides and validates a scenario, loading plugin folders it lists into `registry`.
/// Throws InputError listing every problem found; `override_sources` as for apply_overrides.
MILLSIM_API Scenario load_scenario(const std::filesystem::path& file,
                                   const std::vector<std::string>& overrides,
                                   PluginRegistry& registry,
                                   const std::vector<std::string>& override_sources = {});

/// The same from YAML text (tests, tools); `name` stands in for the file name in messages.
MILLSIM_API Scenario load_scenario_text(const std::string& yaml, const std::string& name,
                                        const std::vector<std::string>& overrides,
                                        PluginRegistry& registry,
                                        const std::filesystem::path& dir = ".");

}  // namespace millsim
