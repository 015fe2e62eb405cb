#include <millsim/registry.hpp>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

PluginRegistry::PluginRegistry() = default;

// Entries hold PluginInfo pointers into their libraries; drop them before the libraries.
PluginRegistry::~PluginRegistry() { entries_.clear(); }

std::vector<fs::path> PluginRegistry::default_search_path() {
  std::vector<fs::path> folders;
  const fs::path kernel_library = boost::dll::this_line_location();
  folders.push_back(kernel_library.parent_path() / "millsim" / "plugins");
  if (const char* env = std::getenv("MILLSIM_PLUGIN_PATH")) {
    std::stringstream list(env);
    std::string folder;
    while (std::getline(list, folder, ':'))
      if (!folder.empty()) folders.emplace_back(folder);
  }
  return folders;
}

void PluginRegistry::load_folder(const fs::path& folder) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(folder, error);
  const fs::path& key = error ? folder : canonical;
  if (std::find(folders_.begin(), folders_.end(), key) != folders_.end()) return;
  folders_.push_back(key);
  if (!fs::is_directory(key)) return;
  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(key)) {
    const std::string file_name = item.path().filename().string();
    if (item.is_regular_file() && file_name.rfind(plugin_file_prefix, 0) == 0 &&
        item.path().extension() == ".so")
      files.push_back(item.path());
  }
  std::sort(files.begin(), files.end());  // deterministic order, hence deterministic messages
  for (const auto& file : files) {
    const std::string problem = try_load(file);
    if (problem.empty()) continue;
    skipped_.push_back({file, problem});
    std::cerr << "millsim: warning: skipped " << problem << "\n";
  }
}

void PluginRegistry::load_library(const fs::path& file) {
  if (const std::string problem = try_load(file); !problem.empty()) throw PluginError(problem);
}

std::string PluginRegistry::try_load(const fs::path& file) {
  auto library = std::make_shared<boost::dll::shared_library>();
  boost::dll::fs::error_code error;
  library->load(file, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local, error);
  if (error) return "plugin library " + file.string() + ": cannot load it: " + error.message();
  if (!library->has("millsim_plugin_info"))
    return "plugin library " + file.string() +
           " has no registration symbol 'millsim_plugin_info' (export one with MILLSIM_PLUGIN(function), see "
           "docs/writing-plugins.md)";
  auto& registration = library->get_alias<PluginInfoFunction>("millsim_plugin_info");
  const PluginInfo& info = registration();
  if (info.api_version != plugin_api_version)
    return "plugin library " + file.string() + " was built for plugin API version " + std::to_string(info.api_version) +
           ", this millsim has version " + std::to_string(plugin_api_version) + "; rebuild the plugin against this millsim";
  if (info.eigen_alignment != EIGEN_MAX_STATIC_ALIGN_BYTES)
    return "plugin library " + file.string() + " was compiled for other CPU flags than this millsim (Eigen alignment " +
           std::to_string(info.eigen_alignment) + " bytes, millsim's " + std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES) +
           "); build it through find_package(millsim), which passes millsim's -march, or with the same MILLSIM_ARCH";
  if (info.name.empty() || info.create == nullptr) return "plugin library " + file.string() + " declares no name or no factory";
  const auto key = std::make_pair(info.kind, info.name);
  if (auto it = entries_.find(key); it != entries_.end())
    throw PluginError("duplicate " + std::string(to_string(info.kind)) + " plugin '" + info.name + "': " +
                      file.string() + " and " + it->second.path.string() +
                      " both register it; remove one from the plugin search path");
  entries_.emplace(key, Entry{&info, file, std::move(library)});
  return {};
}

bool PluginRegistry::contains(PluginKind kind, const std::string& name) const {
  return entries_.count({kind, name}) > 0;
}

const PluginRegistry::Entry& PluginRegistry::entry(PluginKind kind, const std::string& name) const {
  auto it = entries_.find({kind, name});
  if (it != entries_.end()) return it->second;
  std::string valid;
  for (const auto& n : names(kind)) valid += (valid.empty() ? "" : ", ") + n;
  std::string message = "unknown " + std::string(to_string(kind)) + " plugin '" + name + "'; valid names: " +
                        (valid.empty() ? "(none found)" : valid);
  std::string folders, skipped;
  for (const auto& f : folders_) folders += (folders.empty() ? "" : ", ") + f.string();
  for (const auto& s : skipped_) skipped += "; skipped " + s.reason;
  throw InputError(message + " (searched: " + folders + skipped + ")");
}

const PluginInfo& PluginRegistry::info(PluginKind kind, const std::string& name) const {
  return *entry(kind, name).info;
}

fs::path PluginRegistry::library_path(PluginKind kind, const std::string& name) const {
  return entry(kind, name).path;
}

std::vector<const PluginInfo*> PluginRegistry::plugins(PluginKind kind) const {
  std::vector<const PluginInfo*> out;
  for (const auto& [key, e] : entries_)
    if (key.first == kind) out.push_back(e.info);
  return out;  // std::map order: sorted by name
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto* info : plugins(kind)) out.push_back(info->name);
  return out;
}

std::shared_ptr<Plugin> PluginRegistry::create_plugin(PluginKind kind, const std::string& name,
                                                      const PluginArgs& args) const {
  const Entry& e = entry(kind, name);
  if (log_) *log_ << "selecting " << to_string(kind) << " " << name << " from " << e.path.string() << "\n";
  if (!e.info->optimised && !e.warned_unoptimised->exchange(true))
    std::cerr << "millsim: warning: the " << to_string(kind) << " plugin '" << name << "' (" << e.path.string()
              << ") was compiled without optimisation and may run many times slower: build it with "
                 "-DCMAKE_BUILD_TYPE=Release (find_package(millsim) chooses Release when no build type is given)\n";
  std::unique_ptr<Plugin> object = e.info->create(args);
  if (!object) throw PluginError("plugin '" + name + "' returned no object");
  // The deleter owns a reference to the library: the object dies first, then maybe the library.
  auto library = e.library;
  return std::shared_ptr<Plugin>(object.release(), [library](Plugin* p) mutable {
    delete p;
    library.reset();
  });
}

namespace {

std::string param_default(const ParamSpec& spec) {
  if (spec.required()) return "required";
  return *spec.default_value == "null" ? "optional" : "default " + *spec.default_value;
}

void print_plugin_text(std::ostream& out, const PluginInfo& info, const fs::path& path) {
  out << "  " << info.name << " - " << info.summary << "\n";
  out << "    library: " << path.string() << "\n";
  for (const auto& spec : info.params) {
    out << "    " << std::left << std::setw(18) << spec.name << " " << to_string(spec.type);
    if (!spec.unit.empty()) out << ", " << spec.unit;
    out << ", " << param_default(spec);
    if (!spec.range_text().empty()) out << ", " << spec.range_text();
    out << "\n      " << spec.description << "\n";
  }
}

void print_plugin_markdown(std::ostream& out, const PluginInfo& info) {
  out << "### `" << info.name << "`\n\n" << info.summary << "\n\n";
  if (info.params.empty()) {
    out << "No parameters.\n\n";
    return;
  }
  out << "| key | type | unit | default | range | description |\n|---|---|---|---|---|---|\n";
  for (const auto& spec : info.params)
    out << "| `" << spec.name << "` | " << to_string(spec.type) << " | " << spec.unit << " | "
        << param_default(spec) << " | " << spec.range_text() << " | " << spec.description << " |\n";
  out << "\n";
}

}  // namespace

void print_plugins(std::ostream& out, const PluginRegistry& registry, const std::vector<PluginKind>& kinds,
                   bool markdown) {
  if (markdown)
    out << "# Plugin reference\n\nGenerated by `millsim plugins --markdown`; do not edit by hand.\n"
           "A scenario block selects a plugin with `type: <name>`; the other keys are listed below.\n\n";
  for (PluginKind kind : kinds) {
    const auto list = registry.plugins(kind);
    if (markdown) out << "## " << to_string(kind) << "\n\n";
    else out << to_string(kind) << ":\n";
    if (list.empty()) out << (markdown ? "No plugins of this kind are installed yet.\n\n" : "  (none)\n");
    for (const auto* info : list) {
      if (markdown) print_plugin_markdown(out, *info);
      else print_plugin_text(out, *info, registry.library_path(kind, info->name));
    }
  }
}

}  // namespace millsim
