#pragma once
/// Reading a YAML scenario into a Scenario (docs/scenarios.md): overrides, validation of every
/// block against its schema and the selected plugins' own, bodies and mills built, `dt: auto`
/// resolved.
#include <millsim/app/files/yaml_file.hpp>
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
