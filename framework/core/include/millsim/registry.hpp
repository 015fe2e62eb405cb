#pragma once
/// Finds plugin libraries on a search path, checks them and creates plugin objects by name.
#include <millsim/error.hpp>
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace boost::dll {
class shared_library;
}

namespace millsim {

/// Plugin objects keep their library loaded: they are destroyed before it is unloaded.
template <class T>
using PluginPtr = std::shared_ptr<T>;

/// File names the registry loads: millsim_plugin_<kind>_<name>.so
inline constexpr const char* plugin_file_prefix = "millsim_plugin_";

class MILLSIM_API PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The kernel's own plugin folder (next to the kernel library, in the build and install
  /// trees), then every folder of MILLSIM_PLUGIN_PATH (colon-separated).
  static std::vector<std::filesystem::path> default_search_path();

  /// Loads every plugin library in `folder` (not recursive); a missing folder is ignored. A
  /// library that cannot be loaded (not a library, no registration symbol, another plugin API
  /// version or CPU flags) is skipped with a warning on stderr that gives its reason, and the
  /// reason is kept: asking for a plugin that is then not found names the skipped libraries.
  /// Throws PluginError for a name already registered for the same kind (which library was
  /// meant cannot be guessed).
  void load_folder(const std::filesystem::path& folder);
  /// Loads one library file; throws PluginError for any problem.
  void load_library(const std::filesystem::path& file);

  /// A library load_folder skipped, and why.
  struct Skipped {
    std::filesystem::path path;
    std::string reason;
  };
  const std::vector<Skipped>& skipped() const { return skipped_; }
  /// Where messages such as "selecting <kind> <name> from <path>" go (nullptr: nowhere).
  void set_log(std::ostream* log) { log_ = log; }

  bool contains(PluginKind kind, const std::string& name) const;
  /// Throws InputError naming the valid plugins of that kind if `name` is unknown.
  const PluginInfo& info(PluginKind kind, const std::string& name) const;
  std::filesystem::path library_path(PluginKind kind, const std::string& name) const;
  std::vector<const PluginInfo*> plugins(PluginKind kind) const;
  std::vector<std::string> names(PluginKind kind) const;
  const std::vector<std::filesystem::path>& folders() const { return folders_; }

  /// Creates a plugin of the given interface; its library stays loaded while the object lives.
  template <class T>
  PluginPtr<T> create(PluginKind kind, const std::string& name, const PluginArgs& args) const {
    std::shared_ptr<Plugin> object = create_plugin(kind, name, args);
    auto typed = std::dynamic_pointer_cast<T>(object);
    if (!typed) throw PluginError("plugin '" + name + "' does not implement the " +
                                  std::string(to_string(kind)) + " interface");
    return typed;
  }

 private:
  struct Entry {
    const PluginInfo* info;
    std::filesystem::path path;
    std::shared_ptr<boost::dll::shared_library> library;
    /// An unoptimised plugin is reported once per registry (create_plugin is const and may run
    /// on several threads' behalf).
    std::shared_ptr<std::atomic<bool>> warned_unoptimised = std::make_shared<std::atomic<bool>>(false);
  };
  std::shared_ptr<Plugin> create_plugin(PluginKind kind, const std::string& name,
                                        const PluginArgs& args) const;
  const Entry& entry(PluginKind kind, const std::string& name) const;
  std::map<std::pair<PluginKind, std::string>, Entry> entries_;
  /// Loads `file`, or returns why it cannot be (a duplicate name throws).
  std::string try_load(const std::filesystem::path& file);
  std::vector<std::filesystem::path> folders_;
  std::vector<Skipped> skipped_;
  std::ostream* log_ = nullptr;
};

/// Prints plugins with their parameters (text for the terminal, or Markdown for docs/).
MILLSIM_API void print_plugins(std::ostream& out, const PluginRegistry& registry,
                               const std::vector<PluginKind>& kinds, bool markdown);

}  // namespace millsim
