// What computed a run: library hashes (docs/state.md#what-computed-a-run).
#include <millsim/app/run/provenance.hpp>

#include <millsim/app/files/json.hpp>
#include <millsim/atomic_file.hpp>
#include <millsim/io/csv.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>

#include <boost/dll/runtime_symbol_info.hpp>

#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

void Fingerprint::add(const std::string& bytes) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  h = (h ^ 0xff) * 1099511628211ull;  // a separator, so that "ab"+"c" differs from "a"+"bc"
}

void Fingerprint::add_file(const fs::path& file) {
  add(file.string());
  add(read_text_file(file));
}

std::string Fingerprint::hex() const {
  std::ostringstream out;
  out << std::hex << std::setw(16) << std::setfill('0') << h;
  return out.str();
}

std::string file_hash(const fs::path& file) {
  struct Known {
    std::uintmax_t size;
    fs::file_time_type modified;
    std::string hash;
  };
  static std::mutex mutex;
  static std::map<fs::path, Known> known;
  std::error_code error;
  const std::uintmax_t size = fs::file_size(file, error);
  const fs::file_time_type modified = error ? fs::file_time_type{} : fs::last_write_time(file, error);
  if (error) return "missing";
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = known.find(file); it != known.end() && it->second.size == size && it->second.modified == modified)
    return it->second.hash;
  Fingerprint f;
  f.add(read_text_file(file));
  known[file] = {size, modified, f.hex()};
  return f.hex();
}

namespace {

LibraryHash library(const std::string& role, const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::canonical(path, error);
  const fs::path& file = error ? path : canonical;
  return {role, file, file_hash(file)};
}

/// millsim's own libraries, found from a function each defines.
std::vector<LibraryHash> own_libraries() {
  return {library("libmillsim", boost::dll::symbol_location_ptr(&print_plugins).string()),
          library("libmillsim_io", boost::dll::symbol_location_ptr(&read_csv_columns).string()),
          library("libmillsim_app", boost::dll::this_line_location().string())};
}

}  // namespace

LibraryHash plugin_library(const PluginRegistry& registry, PluginKind kind, const std::string& name) {
  return library(std::string(to_string(kind)) + " " + name, registry.library_path(kind, name));
}

std::vector<LibraryHash> scenario_libraries(const Scenario& scenario, const PluginRegistry& registry) {
  std::vector<LibraryHash> out = own_libraries();
  auto add = [&](const PluginSelection& s) {
    const LibraryHash lib = plugin_library(registry, s.kind, s.name);
    for (const LibraryHash& known : out)
      if (known.role == lib.role) return;  // two blocks of one plugin: one library
    out.push_back(lib);
  };
  add(scenario.detector);
  add(scenario.contact_law);
  for (const PluginSelection& s : scenario.wear_models) add(s);
  for (const PluginSelection& s : scenario.recorders) add(s);
  return out;
}

void add_libraries(Fingerprint& f, const std::vector<LibraryHash>& libraries) {
  f.add("plugin API " + std::to_string(plugin_api_version));
  for (const LibraryHash& lib : libraries) {
    f.add(lib.role);
    f.add(lib.hash);
  }
}

YAML::Node libraries_node(const std::vector<LibraryHash>& libraries) {
  YAML::Node node(YAML::NodeType::Map);
  node["plugin_api_version"] = plugin_api_version;
  for (const LibraryHash& lib : libraries) {
    YAML::Node entry(YAML::NodeType::Map);
    entry["path"] = lib.path.string();
    entry["hash"] = lib.hash;
    node[lib.role] = entry;
  }
  return node;
}

std::string libraries_json(const std::vector<LibraryHash>& libraries) {
  std::ostringstream json;
  json << "{\"plugin_api_version\": " << plugin_api_version;
  for (const LibraryHash& lib : libraries)
    json << ",\n    " << json_string(lib.role) << ": {\"path\": " << json_string(lib.path.string())
         << ", \"hash\": " << json_string(lib.hash) << "}";
  json << "}";
  return json.str();
}

std::string library_change_text(const std::vector<std::string>& changes) {
  return "a library that computes it has changed (" + joined(changes) + ")";
}

std::vector<std::string> library_changes(const YAML::Node& recorded, const std::vector<LibraryHash>& now) {
  // a const node's operator[] gives an invalid node for a missing key: IsDefined() first
  if (!recorded.IsDefined() || !recorded.IsMap()) return {"no record of the libraries that computed it (an older millsim ran it)"};
  std::vector<std::string> changes;
  const YAML::Node api = recorded["plugin_api_version"];
  if (!api.IsDefined() || api.as<int>(-1) != plugin_api_version)
    changes.push_back("plugin API version " + (api.IsDefined() ? api.as<std::string>("?") : std::string("?")) + " then, " +
                      std::to_string(plugin_api_version) + " now");
  for (const LibraryHash& lib : now) {
    const YAML::Node before = recorded[lib.role];
    if (!before.IsDefined() || !before.IsMap()) changes.push_back(lib.role + ": not used before (" + lib.path.string() + ")");
    else if (!before["hash"].IsDefined() || before["hash"].as<std::string>("") != lib.hash)
      changes.push_back(lib.role + ": " +
                        (before["path"].IsDefined() && before["path"].as<std::string>("") == lib.path.string() ? "rebuilt" : "another library") +
                        " (" + lib.path.string() + ")");
  }
  for (const auto& entry : recorded) {
    const std::string role = entry.first.as<std::string>("");
    if (role == "plugin_api_version") continue;
    bool used = false;
    for (const LibraryHash& lib : now) used = used || lib.role == role;
    if (!used) changes.push_back(role + ": used then, not now");
  }
  return changes;
}

}  // namespace millsim
