#include <millsim/params.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace millsim {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::number: return "number";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::string: return "string";
    case ParamType::choice: return "choice";
    case ParamType::vec3: return "vector [x, y, z]";
    case ParamType::number_list: return "list of numbers";
    case ParamType::node: return "block";
  }
  return "?";
}

namespace {

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

ParamSpec make_spec(std::string name, ParamType type, std::string unit, std::string description) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.unit = std::move(unit);
  spec.description = std::move(description);
  return spec;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t above = row[j];
      std::size_t substitution = diagonal + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string join_names(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

bool parse_double(const YAML::Node& node, double& value) {
  if (!node.IsScalar()) return false;
  try {
    value = node.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

std::string ParamSpec::range_text() const {
  if (type == ParamType::choice) return "one of " + join_names(choices);
  bool has_min = std::isfinite(min);
  bool has_max = std::isfinite(max);
  if (has_min && has_max)
    return std::string(min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_exclusive ? ")" : "]");
  if (has_min) return std::string(min_exclusive ? "> " : ">= ") + format_number(min);
  if (has_max) return std::string(max_exclusive ? "< " : "<= ") + format_number(max);
  return "";
}

ParamSpec ParamSpec::number(std::string name, std::string unit, std::string description) {
  return make_spec(std::move(name), ParamType::number, std::move(unit), std::move(description));
}
ParamSpec ParamSpec::integer(std::string name, std::string description) {
  return make_spec(std::move(name), ParamType::integer, "-", std::move(description));
}
ParamSpec ParamSpec::boolean(std::string name, std::string description) {
  return make_spec(std::move(name), ParamType::boolean, "", std::move(description));
}
ParamSpec ParamSpec::string(std::string name, std::string description) {
  return make_spec(std::move(name), ParamType::string, "", std::move(description));
}
ParamSpec ParamSpec::choice(std::string name, std::vector<std::string> options, std::string description) {
  ParamSpec spec = make_spec(std::move(name), ParamType::choice, "", std::move(description));
  spec.choices = std::move(options);
  return spec;
}
ParamSpec ParamSpec::vec3(std::string name, std::string unit, std::string description) {
  return make_spec(std::move(name), ParamType::vec3, std::move(unit), std::move(description));
}
ParamSpec ParamSpec::number_list(std::string name, std::string unit, std::string description) {
  return make_spec(std::move(name), ParamType::number_list, std::move(unit), std::move(description));
}
ParamSpec ParamSpec::node(std::string name, std::string description) {
  return make_spec(std::move(name), ParamType::node, "", std::move(description));
}
ParamSpec& ParamSpec::with_default(std::string yaml_text) {
  default_value = std::move(yaml_text);
  return *this;
}
ParamSpec& ParamSpec::positive() { return above(0.0); }
ParamSpec& ParamSpec::non_negative() { return at_least(0.0); }
ParamSpec& ParamSpec::at_least(double value) {
  min = value;
  min_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::above(double value) {
  min = value;
  min_exclusive = true;
  return *this;
}
ParamSpec& ParamSpec::at_most(double value) {
  max = value;
  max_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::below(double value) {
  max = value;
  max_exclusive = true;
  return *this;
}

SourceLocation YamlContext::locate(const YAML::Node& node, const std::string& key_path) const {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  for (const auto& [path, text] : overrides) {
    const bool inside = key_path == path || key_path.rfind(path + ".", 0) == 0;
    // a map the override created on its way (`contacts` of `contacts.mu=0.3`): no line in the file
    const bool created_by_it = mark.is_null() && path.rfind(key_path + ".", 0) == 0;
    // a --set from the command line, or a location a driver recorded (a sweep file's line)
    if (inside || created_by_it) return {text.rfind("--set ", 0) == 0 ? "command line " + text : text, 0, 0};
  }
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& candidate : candidates) {
    std::size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  std::string text = out.c_str();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return (node.IsMap() ? "a map " : "a list ") + text;
}

bool Params::has(const std::string& name) const { return values_.count(name) > 0; }

const YAML::Node& Params::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() && locations_.count(name))  // located but without a value: missing or failed, and reported
    throw InvalidParameterError(join_path(path_, name) + ": no valid value (its error is reported where the key is)");
  if (it == values_.end()) throw InputError(path_ + ": parameter '" + name + "' was not declared or has no value");
  return it->second;
}

double Params::number(const std::string& name) const { return value(name).as<double>(); }
// Validated as a whole number in int's range (check_value), so read through double: YAML's own
// integer conversion refuses forms the validator accepts, such as 1e3 or 099.
long long Params::integer(const std::string& name) const {
  return static_cast<long long>(value(name).as<double>());
}
bool Params::boolean(const std::string& name) const { return value(name).as<bool>(); }
std::string Params::string(const std::string& name) const { return value(name).as<std::string>(); }
Eigen::Vector3d Params::vec3(const std::string& name) const {
  const YAML::Node& node = value(name);
  return {node[0].as<double>(), node[1].as<double>(), node[2].as<double>()};
}
std::vector<double> Params::numbers(const std::string& name) const {
  std::vector<double> out;
  for (const auto& item : value(name)) out.push_back(item.as<double>());
  return out;
}
YAML::Node Params::node(const std::string& name) const { return value(name); }
SourceLocation Params::location(const std::string& name) const {
  auto it = locations_.find(name);
  return it == locations_.end() ? block_location_ : it->second;
}

void BlockValidator::error(const YAML::Node& node, const std::string& path, const std::string& message) const {
  diagnostics_.add(context_.locate(node, path), path, message);
}

bool BlockValidator::expect_map(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) return true;
  error(node, path, "expected a map of keys, got " + describe(node));
  return false;
}

bool BlockValidator::expect_sequence(const YAML::Node& node, const std::string& path) const {
  if (node.IsSequence()) return true;
  error(node, path, "expected a list, got " + describe(node));
  return false;
}

void BlockValidator::reject_unknown_keys(const YAML::Node& block, const std::string& path,
                                         const std::vector<std::string>& allowed) const {
  if (!block.IsMap()) return;  // not a map: expect_map's message, where the caller needs one
  std::set<std::string> seen;
  for (const auto& item : block) {
    const std::string key = item.first.Scalar();
    if (!seen.insert(key).second) {
      error(item.first, join_path(path, key), "key given twice");
      continue;
    }
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string message = "unknown key";
    std::string suggestion = closest_match(key, allowed);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    message += " (valid keys: " + join_names(allowed) + ")";
    error(item.first, join_path(path, key), message);
  }
}

namespace {

/// Whether x lies in the spec's range; reports it otherwise.
bool in_range(const BlockValidator& check, const YAML::Node& node, const std::string& path, const ParamSpec& spec,
              double x) {
  bool ok = spec.min_exclusive ? x > spec.min : x >= spec.min;
  ok = ok && (spec.max_exclusive ? x < spec.max : x <= spec.max);
  if (!ok) check.error(node, path, "value " + format_number(x) + " is out of range: expected " + spec.range_text() +
                                       (spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit));
  return ok;
}

/// Whether the item is a finite number (into x); reports it otherwise.
bool finite_number(const BlockValidator& check, const YAML::Node& item, const std::string& item_path, double& x) {
  if (!parse_double(item, x)) {
    check.error(item, item_path, "expected a number, got " + describe(item));
    return false;
  }
  if (!std::isfinite(x)) {
    check.error(item, item_path, "expected a finite number, got " + describe(item));
    return false;
  }
  return true;
}

bool check_integer(const BlockValidator& check, const YAML::Node& node, const std::string& path, const ParamSpec& spec) {
  double x = 0.0;
  if (!finite_number(check, node, path, x)) return false;
  if (x != std::floor(x)) {
    check.error(node, path, "expected an integer, got " + describe(node));
    return false;
  }
  if (!in_range(check, node, path, spec, x)) return false;
  // int's range: every integer parameter is a count, a resolution or a seed, and the
  // builders read them as int
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
    check.error(node, path, "expected an integer between " + std::to_string(std::numeric_limits<int>::min()) + " and " +
                                std::to_string(std::numeric_limits<int>::max()) + ", got " + describe(node));
    return false;
  }
  return true;
}

bool check_choice(const BlockValidator& check, const YAML::Node& node, const std::string& path, const ParamSpec& spec) {
  if (node.IsScalar() && std::find(spec.choices.begin(), spec.choices.end(), node.Scalar()) != spec.choices.end())
    return true;
  std::string message = "expected " + spec.range_text() + ", got " + describe(node);
  std::string suggestion = node.IsScalar() ? closest_match(node.Scalar(), spec.choices) : "";
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  check.error(node, path, message);
  return false;
}

/// A vector of 3 numbers, or a list of numbers each in the spec's range.
bool check_numbers(const BlockValidator& check, const YAML::Node& node, const std::string& path, const ParamSpec& spec) {
  const bool vector = spec.type == ParamType::vec3;
  if (vector ? !node.IsSequence() || node.size() != 3 : !node.IsSequence()) {
    check.error(node, path, vector ? "expected a vector of 3 numbers [x, y, z], got " + describe(node)
                                   : "expected a list of numbers, got " + describe(node));
    return false;
  }
  bool ok = true;
  double x = 0.0;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    ok = (vector ? finite_number(check, node[i], item_path, x)
                 : finite_number(check, node[i], item_path, x) && in_range(check, node, path, spec, x)) &&
         ok;
  }
  return ok;
}

}  // namespace

bool BlockValidator::check_value(const YAML::Node& node, const std::string& path, const ParamSpec& spec) const {
  double x = 0.0;
  switch (spec.type) {
    case ParamType::number:
      return finite_number(*this, node, path, x) && in_range(*this, node, path, spec, x);
    case ParamType::integer:
      return check_integer(*this, node, path, spec);
    case ParamType::boolean: {
      bool flag = false;
      if (node.IsScalar() && YAML::convert<bool>::decode(node, flag)) return true;
      error(node, path, "expected true or false, got " + describe(node));
      return false;
    }
    case ParamType::string:
      if (node.IsScalar() && !node.Scalar().empty()) return true;
      error(node, path, "expected a non-empty string, got " + describe(node));
      return false;
    case ParamType::choice:
      return check_choice(*this, node, path, spec);
    case ParamType::vec3:
    case ParamType::number_list:
      return check_numbers(*this, node, path, spec);
    case ParamType::node:
      return true;
  }
  return false;
}

Params BlockValidator::validate(YAML::Node block, const std::string& path, const ParamSpecs& specs,
                                const std::vector<std::string>& extra_keys) const {
  Params params;
  params.path_ = path;
  params.context_ = shared_context_;
  params.block_location_ = context_.locate(block, path);
  if (block.IsNull() || !block.IsDefined()) block = YAML::Node(YAML::NodeType::Map);
  if (!expect_map(block, path)) return params;

  std::vector<std::string> allowed = extra_keys;
  for (const auto& spec : specs) allowed.push_back(spec.name);
  reject_unknown_keys(block, path, allowed);

  for (const auto& spec : specs) {
    const std::string key_path = join_path(path, spec.name);
    YAML::Node value = block[spec.name];
    if (!value.IsDefined() || value.IsNull()) {
      if (spec.required()) {
        std::string unit = spec.unit.empty() || spec.unit == "-" ? "" : " in " + spec.unit;
        error(block, key_path, "missing required key (" + std::string(to_string(spec.type)) + unit + ": " +
                                   spec.description + ")");
        params.locations_[spec.name] = params.block_location_;  // reported: a builder's request throws
        continue;
      }
      if (*spec.default_value == "null") continue;
      value = YAML::Load(*spec.default_value);
      block[spec.name] = value;
    }
    params.locations_[spec.name] = context_.locate(value, key_path);
    if (check_value(value, key_path, spec)) {
      params.values_[spec.name] = value;
    } else if (spec.default_value && *spec.default_value != "null") {
      // the error is reported; the default stands in so that the block's builder and its
      // cross-checks go on (and report what else is wrong) instead of stopping at this key
      params.values_[spec.name] = YAML::Load(*spec.default_value);
    }
  }
  return params;
}

}  // namespace millsim
