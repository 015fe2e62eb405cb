#pragma once
/// Declarative parameter schemas. A plugin (or a kernel block) lists its parameters once; the
/// same list validates the YAML block, fills in defaults, and is printed by `millsim plugins`.
#include <millsim/error.hpp>
#include <millsim/export.hpp>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace millsim {

enum class ParamType { number, integer, boolean, string, choice, vec3, number_list, node };
MILLSIM_API const char* to_string(ParamType type);

/// One documented parameter: name, type, unit, default, range, description.
struct MILLSIM_API ParamSpec {
  std::string name;
  ParamType type = ParamType::number;
  std::string unit;  ///< SI unit, "-" for dimensionless, empty where meaningless
  std::string description;
  std::optional<std::string> default_value;  ///< YAML text; no default means required
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;  ///< for ParamType::choice

  bool required() const { return !default_value.has_value(); }
  /// "> 0", "[0, 1]", "one of a, b" or "" when unrestricted.
  std::string range_text() const;

  // Builders, so a schema reads as one line per parameter.
  static ParamSpec number(std::string name, std::string unit, std::string description);
  static ParamSpec integer(std::string name, std::string description);
  static ParamSpec boolean(std::string name, std::string description);
  static ParamSpec string(std::string name, std::string description);
  static ParamSpec choice(std::string name, std::vector<std::string> choices, std::string description);
  static ParamSpec vec3(std::string name, std::string unit, std::string description);
  static ParamSpec number_list(std::string name, std::string unit, std::string description);
  static ParamSpec node(std::string name, std::string description);
  ParamSpec& with_default(std::string yaml_text);
  ParamSpec& positive();                  ///< > 0
  ParamSpec& non_negative();              ///< >= 0
  ParamSpec& at_least(double value);      ///< >= value
  ParamSpec& above(double value);         ///< > value
  ParamSpec& at_most(double value);       ///< <= value
  ParamSpec& below(double value);         ///< < value
};
using ParamSpecs = std::vector<ParamSpec>;

/// Context of the YAML being read: the file name and the keys overridden on the command line,
/// so that every message can say where a value came from.
struct MILLSIM_API YamlContext {
  std::string file;
  std::map<std::string, std::string> overrides;  ///< key path -> "--set key=value", or where a driver took it from
  SourceLocation locate(const YAML::Node& node, const std::string& key_path) const;
};

/// Validated parameter values of one block, with defaults filled in.
class MILLSIM_API Params {
 public:
  Params() = default;
  bool has(const std::string& name) const;
  /// Whether the key is missing though required, or was given a value that failed its schema
  /// (without a default to stand in): its error is reported, so checks across keys that involve
  /// it are better left out (they would judge a value the user did not write).
  bool failed(const std::string& name) const { return locations_.count(name) > 0 && values_.count(name) == 0; }
  double number(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::string string(const std::string& name) const;
  Eigen::Vector3d vec3(const std::string& name) const;
  std::vector<double> numbers(const std::string& name) const;
  YAML::Node node(const std::string& name) const;
  /// Where a parameter's value is; for a parameter that was not given, where its block is.
  SourceLocation location(const std::string& name) const;
  const std::string& path() const { return path_; }
  const YamlContext& context() const { return *context_; }

 private:
  friend class BlockValidator;
  const YAML::Node& value(const std::string& name) const;
  std::map<std::string, YAML::Node> values_;
  std::map<std::string, SourceLocation> locations_;
  std::string path_;
  SourceLocation block_location_;
  std::shared_ptr<const YamlContext> context_ = std::make_shared<const YamlContext>();  // outlives the scenario
};

/// Validates YAML blocks against schemas, collecting every error instead of stopping at the first.
class MILLSIM_API BlockValidator {
 public:
  BlockValidator(const YamlContext& context, Diagnostics& diagnostics)
      : context_(context), shared_context_(std::make_shared<const YamlContext>(context)), diagnostics_(diagnostics) {}

  /// Checks `block` (a map at `path`) against `specs`, reporting unknown keys (with a suggestion),
  /// missing required keys, wrong types and out-of-range values. Missing optional keys get their
  /// default, written back into the block so the resolved scenario shows them. Keys listed in
  /// `extra_keys` are accepted without being checked (a selector such as "type").
  Params validate(YAML::Node block, const std::string& path, const ParamSpecs& specs,
                  const std::vector<std::string>& extra_keys = {}) const;

  /// Reports an error unless `node` is a map; returns whether it is.
  bool expect_map(const YAML::Node& node, const std::string& path) const;
  bool expect_sequence(const YAML::Node& node, const std::string& path) const;
  /// Reports keys of `block` not in `allowed`, with a "did you mean" suggestion (nothing when
  /// `block` is not a map: expect_map says so where a map is needed).
  void reject_unknown_keys(const YAML::Node& block, const std::string& path,
                           const std::vector<std::string>& allowed) const;
  void error(const YAML::Node& node, const std::string& path, const std::string& message) const;
  const YamlContext& context() const { return context_; }
  Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  bool check_value(const YAML::Node& node, const std::string& path, const ParamSpec& spec) const;
  const YamlContext& context_;
  std::shared_ptr<const YamlContext> shared_context_;  ///< what Params keep
  Diagnostics& diagnostics_;
};

/// Joins a key path: join_path("time", "dt") == "time.dt", join_path("", "dt") == "dt".
MILLSIM_API std::string join_path(const std::string& parent, const std::string& key);
/// The closest candidate by edit distance, or "" if none is close enough to be a likely typo.
MILLSIM_API std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
/// A node's text for messages: scalars as written, other nodes as flow YAML.
MILLSIM_API std::string describe(const YAML::Node& node);

}  // namespace millsim
