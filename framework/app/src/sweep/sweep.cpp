#include <millsim/atomic_file.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/params.hpp>
#include <millsim/version.hpp>

#include <millsim/app/files/json.hpp>
#include "sweep_internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

std::string location(const YamlContext& context, const YAML::Node& node) {
  const SourceLocation where = context.locate(node, "");
  std::ostringstream text;
  text << where.file;
  if (where.line > 0) text << ":" << where.line << ":" << where.column;
  return text.str();
}

/// A value as it appears in a run folder's name: a scalar as written, a plugin block by its type.
std::string value_label(const YAML::Node& value) {
  std::string text;
  if (value.IsScalar()) text = value.Scalar();
  else if (const auto type = scalar_at(value, "type")) text = *type;
  else {
    YAML::Emitter out;
    out << YAML::Flow << value;
    text = out.c_str();
  }
  std::string clean;
  for (char c : text) clean += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == '_') ? c : '-';
  return clean.empty() ? "-" : clean;
}

/// The shortest unambiguous name of each key: its last part, or the whole path where two swept
/// keys share a last part.
std::map<std::string, std::string> short_key_names(const std::vector<std::string>& keys) {
  std::map<std::string, int> count;
  auto last = [](const std::string& key) { return key.substr(key.find_last_of('.') + 1); };
  for (const std::string& key : keys) ++count[last(key)];
  std::map<std::string, std::string> names;
  for (const std::string& key : keys) names[key] = count[last(key)] > 1 ? key : last(key);
  return names;
}

struct RawVariant {
  std::string name;  ///< given in the file, or empty
  YAML::Node name_node;
  std::vector<std::pair<std::string, YAML::Node>> values;
};

void expand_grid(const BlockValidator& check, const YAML::Node& grid, const std::string& path, std::vector<RawVariant>& out) {
  if (!check.expect_map(grid, path)) return;
  std::vector<std::pair<std::string, YAML::Node>> axes;
  bool ok = true;
  for (const auto& entry : grid) {
    if (!entry.first.IsScalar()) {
      check.error(entry.first, path, "expected a key path (a.b.c) as the key");
      ok = false;
      continue;
    }
    const std::string key = entry.first.Scalar();
    if (!entry.second.IsSequence() || entry.second.size() == 0) {
      check.error(entry.second, path + "." + key, "expected a non-empty list of values");
      ok = false;
      continue;
    }
    axes.emplace_back(key, entry.second);
  }
  if (!ok) return;
  std::vector<std::size_t> at(axes.size(), 0);
  while (!axes.empty()) {  // the first key varies slowest
    RawVariant v;
    for (std::size_t a = 0; a < axes.size(); ++a) v.values.emplace_back(axes[a].first, axes[a].second[at[a]]);
    out.push_back(v);
    std::size_t a = axes.size();
    while (a > 0 && ++at[a - 1] == axes[a - 1].second.size()) at[--a] = 0;
    if (a == 0) break;
  }
}

void expand_list(const BlockValidator& check, const YAML::Node& list, std::vector<RawVariant>& out) {
  if (!check.expect_sequence(list, "study.variants")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "study.variants." + std::to_string(i);
    if (!check.expect_map(list[i], path)) continue;
    RawVariant v;
    for (const auto& entry : list[i]) {
      if (!entry.first.IsScalar()) {
        check.error(entry.first, path, "expected a key path (a.b.c) as the key");
        continue;
      }
      const std::string key = entry.first.Scalar();
      if (key == "name") {
        v.name = entry.second.as<std::string>("");
        v.name_node = entry.second;
      } else {
        v.values.emplace_back(key, entry.second);
      }
    }
    out.push_back(v);
  }
}

std::string override_text(const std::string& key, const YAML::Node& value) {
  YAML::Emitter out;
  out << YAML::Flow << value;
  return key + "=" + out.c_str();
}

/// Names, overrides and sources of the expanded variants; every key checked as a key path.
std::vector<SweepVariant> name_variants(const BlockValidator& check, const std::vector<RawVariant>& raw,
                                        std::vector<std::string>& keys) {
  for (const RawVariant& v : raw)
    for (const auto& [key, value] : v.values) {
      const bool bad = key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos;
      if (bad) check.error(value, key, "'" + key + "' is not a key path (a.b.c)");
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
  const std::map<std::string, std::string> short_names = short_key_names(keys);
  std::vector<SweepVariant> variants;
  std::map<std::string, std::size_t> seen;
  for (const RawVariant& r : raw) {
    SweepVariant v;
    v.values = r.values;
    for (const auto& [key, value] : r.values) v.name += (v.name.empty() ? "" : "_") + short_names.at(key) + "=" + value_label(value);
    if (!r.name.empty()) v.name = r.name;
    if (v.name.empty()) v.name = "base";
    if (v.name.find('/') != std::string::npos || v.name == "." || v.name == ".." || v.name.front() == '-')
      check.error(r.name_node, "study.variants", "'" + v.name + "' cannot name a folder (no '/', no leading '-')");
    if (v.name.size() > 200)
      check.error(r.name_node.IsDefined() ? r.name_node : r.values.front().second, "study.variants",
                  "the variant's name '" + v.name.substr(0, 40) + "...' is " + std::to_string(v.name.size()) +
                      " characters long (at most 200 make a folder name): give it a `name`");
    if (auto it = seen.find(v.name); it != seen.end())
      check.error(r.name_node.IsDefined() ? r.name_node : (r.values.empty() ? YAML::Node() : r.values.front().second),
                  "study", "two variants are both named '" + v.name + "' (variants " + std::to_string(it->second + 1) +
                               " and " + std::to_string(variants.size() + 1) + "): give one a `name`");
    seen[v.name] = variants.size();
    for (const auto& [key, value] : r.values) {
      v.overrides.push_back(override_text(key, value));
      v.sources.push_back(location(check.context(), value) + " (variant " + v.name + ")");
    }
    variants.push_back(v);
  }
  return variants;
}

void read_continuation(const BlockValidator& check, const YAML::Node& block, Sweep& sweep) {
  if (!block.IsDefined() || block.IsNull()) return;
  static const ParamSpecs specs{
      ParamSpec::string("from", "the scenario whose final state every variant continues (run first when its output "
                                "folder has none)"),
      ParamSpec::number("settle_s", "s", "simulated time from that state before the averaging window").non_negative(),
      ParamSpec::number("record_s", "s", "the averaging window").positive()};
  if (!check.expect_map(block, "study.continue")) return;
  const Params p = check.validate(block, "study.continue", specs);
  if (!p.has("from") || !p.has("settle_s") || !p.has("record_s")) return;
  SweepContinuation c;
  c.scenario = (sweep.dir / p.string("from")).lexically_normal();
  c.settle_s = p.number("settle_s");
  c.record_s = p.number("record_s");
  if (!fs::exists(c.scenario)) check.error(block["from"], "study.continue.from", c.scenario.string() + ": no such file");
  sweep.continuation = c;
}

void read_report_window(const BlockValidator& check, const YAML::Node& block, Sweep& sweep) {
  if (!block.IsDefined() || block.IsNull()) return;
  static const ParamSpecs specs{
      ParamSpec::number("from_s", "s", "averaging window start (default: continue's, else the steady state)").non_negative().with_default("null"),
      ParamSpec::number("to_s", "s", "averaging window end (default: the run's end)").non_negative().with_default("null")};
  if (!check.expect_map(block, "study.report")) return;
  const Params p = check.validate(block, "study.report", specs);
  if (p.has("from_s")) sweep.report_from_s = p.number("from_s");
  if (p.has("to_s")) sweep.report_to_s = p.number("to_s");
}

void read_slurm(const BlockValidator& check, const YAML::Node& block, Sweep& sweep) {
  if (!block.IsDefined() || block.IsNull()) return;
  if (!check.expect_map(block, "study.slurm")) return;
  check.reject_unknown_keys(block, "study.slurm", {"options"});
  const YAML::Node options = block["options"];
  if (!options.IsDefined()) return;
  if (!check.expect_sequence(options, "study.slurm.options")) return;
  for (const YAML::Node& o : options) {
    const std::string text = o.as<std::string>("");
    if (text.rfind("--", 0) != 0) check.error(o, "study.slurm.options", "expected an sbatch option such as --time=01:00:00, got '" + text + "'");
    else sweep.sbatch_options.push_back(text);
  }
}

}  // namespace

bool is_sweep_file(const fs::path& file) { return input_kind(file) == InputKind::sweep; }

namespace {

Sweep read_sweep_file(const fs::path& file, const std::vector<std::string>& overrides, Diagnostics& diagnostics) {
  YAML::Node root = load_yaml_file(file);
  YamlContext context{file.string(), {}};
  apply_overrides(root, overrides, context);
  BlockValidator check(context, diagnostics);
  if (!check.expect_map(root, "")) diagnostics.throw_if_any();
  Sweep sweep;
  sweep.file = fs::absolute(file);
  sweep.dir = sweep.file.parent_path();
  check.reject_unknown_keys(root, "", {"study"});
  static const ParamSpecs specs{
      ParamSpec::choice("type", {"sweep"}, "the kind of study: sweep, variants of a base scenario or study"),
      ParamSpec::string("name", "sweep name (output folder runs/<name>)"),
      ParamSpec::string("base", "the base scenario or wear study, relative to the sweep file"),
      ParamSpec::node("set", "overrides of the base's keys for every variant, [\"a.b=value\", ...]").with_default("[]"),
      ParamSpec::node("continue", "{from: SCENARIO, settle_s, record_s}: every variant continues that scenario's final "
                                  "state for settle_s + record_s and is averaged over the last record_s").with_default("null"),
      ParamSpec::node("grid", "{key: [values], ...} (the cartesian product, first key slowest), or a list of such "
                              "grids").with_default("null"),
      ParamSpec::node("variants", "[{key: value, ..., name: optional}, ...]: explicit variants, after the grid's").with_default("[]"),
      ParamSpec::node("report", "{from_s, to_s}: the averaging window of every variant's report").with_default("null"),
      ParamSpec::node("slurm", "{options: [\"--time=01:00:00\", ...]}: sbatch options for `--slurm`").with_default("null")};
  const YAML::Node block = root["study"];
  if (!check.expect_map(block, "study")) diagnostics.throw_if_any();
  const Params p = check.validate(block, "study", specs);
  diagnostics.throw_if_any();
  sweep.name = p.string("name");
  sweep.base = (sweep.dir / p.string("base")).lexically_normal();
  if (!fs::exists(sweep.base)) {
    check.error(block["base"], "study.base", sweep.base.string() + ": no such file");
  } else if (is_study_file(sweep.base)) {
    sweep.base_is_study = true;
    if (is_sweep_file(sweep.base)) check.error(block["base"], "study.base", sweep.base.string() + " is a sweep: a sweep's base is a scenario or a wear study");
  }
  const YAML::Node set = p.node("set");
  if (check.expect_sequence(set, "study.set"))
    for (const YAML::Node& o : set) {
      sweep.set.push_back(o.as<std::string>(""));
      sweep.set_sources.push_back(location(context, o) + " (study.set)");
    }
  read_continuation(check, block["continue"], sweep);
  if (sweep.continuation && sweep.base_is_study)
    check.error(block["continue"], "study.continue", "a sweep of a wear study has no `continue` (its study's steps continue each other)");
  read_report_window(check, block["report"], sweep);
  read_slurm(check, block["slurm"], sweep);
  std::vector<RawVariant> raw;
  const YAML::Node grid = p.has("grid") ? p.node("grid") : YAML::Node();
  if (grid.IsSequence()) {
    for (std::size_t g = 0; g < grid.size(); ++g) expand_grid(check, grid[g], "study.grid." + std::to_string(g), raw);
  } else if (grid.IsDefined() && !grid.IsNull()) {
    expand_grid(check, grid, "study.grid", raw);
  }
  expand_list(check, p.node("variants"), raw);
  diagnostics.throw_if_any();
  sweep.variants = name_variants(check, raw, sweep.keys);
  if (sweep.variants.empty()) check.error(block, "study", "the sweep has no variants: give a `grid` or a `variants` list");
  diagnostics.throw_if_any();
  sweep.resolved = root;
  return sweep;
}

}  // namespace

Sweep read_sweep(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry&) {
  Diagnostics diagnostics;
  return reporting_diagnostics(diagnostics, [&] { return read_sweep_file(file, overrides, diagnostics); });
}

fs::path sweep_output_dir(const Sweep& sweep, const SweepOptions& options) {
  return options.output_dir.empty() ? fs::path("runs") / sweep.name : options.output_dir;
}

// ---- one variant ----

namespace sweep_detail {

VariantInputs variant_inputs(const Sweep& sweep, const SweepVariant& variant, const fs::path& state) {
  VariantInputs in{sweep.set, sweep.set_sources};
  if (sweep.continuation && !state.empty()) {
    const double start = H5File::open(state).double_attribute("/", "time_s");
    std::ostringstream end;
    end << std::setprecision(17) << start + sweep.continuation->settle_s + sweep.continuation->record_s;
    const std::string source = location(YamlContext{sweep.file.string(), {}}, sweep.resolved["study"]["continue"]) + " (study.continue)";
    YAML::Emitter file;
    file << YAML::DoubleQuoted << fs::absolute(state).string();
    in.overrides.push_back("initial_state.file=" + std::string(file.c_str()));
    in.overrides.push_back("time.end=" + end.str());
    in.sources.insert(in.sources.end(), 2, source);
    in.window_from_s = start + sweep.continuation->settle_s;
  }
  for (std::size_t k = 0; k < variant.overrides.size(); ++k) {
    // without the continued state (not run yet: validation only) its options have nothing to apply to
    const bool state_option = variant.overrides[k].rfind("initial_state", 0) == 0;
    if (sweep.continuation && state.empty() && state_option) continue;
    in.overrides.push_back(variant.overrides[k]);
    in.sources.push_back(variant.sources[k]);
  }
  return in;
}

}  // namespace sweep_detail

}  // namespace millsim
