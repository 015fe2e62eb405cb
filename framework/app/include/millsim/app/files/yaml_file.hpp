#pragma once
/// YAML files as millsim reads them (docs/scenarios.md): parsing with file:line:col errors, size
/// limits, `--set` overrides, and whether a file is a scenario, a wear study or a sweep.
#include <millsim/error.hpp>
#include <millsim/export.hpp>
#include <millsim/params.hpp>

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

/// Applies "a.b.c=value" overrides (value parsed as YAML; numeric parts index sequences; a `*`
/// part stands for every item of a list: "wear.*.record_from=1.0").
/// Records each overridden path in `context` so messages can point at the command line, or at
/// `sources[i]` where given (a sweep file's "file:line:col (variant ...)").
MILLSIM_API void apply_overrides(YAML::Node root, const std::vector<std::string>& overrides,
                                 YamlContext& context, const std::vector<std::string>& sources = {});

/// What a YAML file handed to `millsim run` or `check` is, by its top-level keys alone: a sweep (a
/// `study:` block of `type: sweep`), a wear study (any other `study:` block), else a scenario. A
/// file that does not parse reads as a scenario, whose loading reports the syntax error.
enum class InputKind { scenario, wear_study, sweep };
MILLSIM_API InputKind input_kind(const std::filesystem::path& file);

}  // namespace millsim
