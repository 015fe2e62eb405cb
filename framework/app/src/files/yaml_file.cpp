// YAML files as millsim reads them: parsing with file:line:col errors, the limits checked before
// anything recursive walks a tree, --set overrides, and what kind of input a file is.
#include <millsim/app/files/yaml_file.hpp>

#include <algorithm>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

// Scenarios nest a handful of levels and hold some thousands of nodes. Deeper nesting or an alias
// tree that expands past the limit (the "billion laughs") is refused before anything walks it:
// the validators and the emitter recurse and follow aliases.
constexpr int yaml_depth_limit = 64;
constexpr std::size_t yaml_node_limit = 1'000'000;

struct YamlWalk {
  std::size_t nodes = 0;
  bool too_deep = false;
  bool too_many = false;
};

void walk_yaml(const YAML::Node& node, int depth, YamlWalk& walk) {
  if (walk.too_deep || walk.too_many) return;
  if (++walk.nodes > yaml_node_limit) {
    walk.too_many = true;
    return;
  }
  if (depth > yaml_depth_limit) {
    walk.too_deep = true;
    return;
  }
  if (node.IsSequence()) {
    for (const auto& item : node) walk_yaml(item, depth + 1, walk);
  } else if (node.IsMap()) {
    for (const auto& item : node) {
      walk_yaml(item.first, depth + 1, walk);
      walk_yaml(item.second, depth + 1, walk);
    }
  }
}

}  // namespace

void check_yaml_limits(const YAML::Node& root, const std::string& where) {
  YamlWalk walk;
  walk_yaml(root, 0, walk);
  if (walk.too_deep)
    throw InputError(where + ": YAML nested more than " + std::to_string(yaml_depth_limit) + " levels deep");
  if (walk.too_many)
    throw InputError(where + ": YAML with more than " + std::to_string(yaml_node_limit) +
                     " nodes once its aliases are expanded");
}

std::optional<std::string> scalar_at(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return {};
  const YAML::Node value = map[key];
  if (!value.IsDefined() || !value.IsScalar()) return {};
  return value.Scalar();
}

YAML::Node load_yaml_file(const fs::path& file) {
  require_readable_file(file);
  try {
    YAML::Node root = YAML::LoadFile(file.string());
    check_yaml_limits(root, file.string());
    return root;
  } catch (const YAML::ParserException& e) {
    throw InputError(std::vector<Diagnostic>{
        {{file.string(), e.mark.line + 1, e.mark.column + 1}, "", "YAML syntax error: " + e.msg}});
  } catch (const YAML::BadFile&) {
    throw InputError(file.string() + ": cannot read file");
  }
}

namespace {

/// A sequence index of at most 9 digits (no list is longer), else none.
std::optional<std::size_t> index_of(const std::string& part) {
  if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) return {};
  return std::stoul(part);
}

/// Walks `path` from `node`, creating maps on the way; sequence items are addressed by index.
void set_path(YAML::Node node, const std::vector<std::string>& parts, const YAML::Node& value,
              const std::string& text) {
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (node.IsSequence()) {
      const auto index = index_of(part);
      if (!index || *index >= node.size())
        throw InputError("--set " + text + ": '" + part + "' is not an index of the list (size " +
                         std::to_string(node.size()) + ")");
      node.reset(node[*index]);
      continue;
    }
    if (node.IsScalar())
      throw InputError("--set " + text + ": '" + part + "' is inside a value, not a map");
    YAML::Node child = node[part];
    if (!child.IsDefined() || child.IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[part]);
  }
  const std::string& last = parts.back();
  if (node.IsScalar())
    throw InputError("--set " + text + ": '" + last + "' is inside a value, not a map");
  if (node.IsSequence()) {
    const auto index = index_of(last);
    if (!index || *index >= node.size())
      throw InputError("--set " + text + ": '" + last + "' is not an index of the list");
    node[*index] = value;
  } else {
    node[last] = value;
  }
}

std::string joined_path(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : ".") + part;
  return out;
}

/// The concrete paths a path with `*` parts names: a `*` on a list stands for each of its items
/// (`wear.*.record_from`: every wear model's). Reads `node` without creating anything.
void expand_wildcards(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i,
                      std::vector<std::string>& prefix, std::vector<std::vector<std::string>>& out, const std::string& text) {
  if (i == parts.size()) {
    out.push_back(prefix);
    return;
  }
  const std::string& part = parts[i];
  if (part == "*") {  // (an undefined node: a key that is not there)
    std::string where = "the scenario's top level";
    if (!prefix.empty()) where = std::string(1, '\'').append(joined_path(prefix)).append(1, '\'');  // GCC 12's -Wrestrict misfires on "'" + s
    if (!node.IsDefined() || !node.IsSequence())
      throw InputError("--set " + text + ": '*' stands for every item of a list, and " + where + " is not a list");
    if (node.size() == 0) throw InputError("--set " + text + ": '*' stands for every item of a list, and " + where + " is empty");
    for (std::size_t k = 0; k < node.size(); ++k) {
      prefix.push_back(std::to_string(k));
      expand_wildcards(node[k], parts, i + 1, prefix, out, text);
      prefix.pop_back();
    }
    return;
  }
  YAML::Node child(YAML::NodeType::Undefined);
  if (node.IsDefined() && node.IsSequence()) {
    if (const auto index = index_of(part); index && *index < node.size()) child.reset(node[*index]);
  } else if (node.IsDefined() && node.IsMap()) {
    if (const YAML::Node found = node[part]; found.IsDefined()) child.reset(found);
  }
  prefix.push_back(part);
  expand_wildcards(child, parts, i + 1, prefix, out, text);
  prefix.pop_back();
}

/// One "a.b.c=value" override (a `*` part: every item of that list); errors name it as "--set
/// ...". Returns the concrete paths it set.
std::vector<std::string> apply_override(YAML::Node root, const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw InputError("--set " + text + ": expected key.path=value");
  const std::string path = text.substr(0, equals);
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw InputError("--set " + text + ": empty key in '" + path + "'");
    parts.push_back(part);
  }
  if (path.back() == '.') throw InputError("--set " + text + ": empty key in '" + path + "'");
  if (parts.size() > static_cast<std::size_t>(yaml_depth_limit))
    throw InputError("--set " + text + ": a key path deeper than " + std::to_string(yaml_depth_limit) + " levels");
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(equals + 1));
    check_yaml_limits(value, "--set " + path);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + text + ": the value is not valid YAML: " + e.msg);
  }
  if (std::find(parts.begin(), parts.end(), "*") == parts.end()) {
    set_path(root, parts, value, text);
    return {path};
  }
  std::vector<std::vector<std::string>> concrete;
  std::vector<std::string> prefix;
  expand_wildcards(root, parts, 0, prefix, concrete, text);
  std::vector<std::string> paths;
  for (const std::vector<std::string>& each : concrete) {
    set_path(root, each, YAML::Clone(value), text);
    paths.push_back(joined_path(each));
  }
  return paths;
}

}  // namespace

void apply_overrides(YAML::Node root, const std::vector<std::string>& overrides, YamlContext& context,
                     const std::vector<std::string>& sources) {
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const bool sourced = i < sources.size();
    std::vector<std::string> paths;
    try {
      paths = apply_override(root, overrides[i]);
    } catch (const InputError& e) {
      if (!sourced) throw;
      throw InputError(sources[i] + ": " + e.what());
    }
    for (const std::string& path : paths) context.overrides[path] = sourced ? sources[i] : "--set " + overrides[i];
  }
}

InputKind input_kind(const fs::path& file) {
  YAML::Node root;
  try {
    root = load_yaml_file(file);
  } catch (const InputError&) {
    return InputKind::scenario;  // loaded as one, it reports the error
  }
  if (!root.IsMap() || !root["study"].IsDefined()) return InputKind::scenario;
  return scalar_at(root["study"], "type") == "sweep" ? InputKind::sweep : InputKind::wear_study;
}

}  // namespace millsim
