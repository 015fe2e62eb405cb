#pragma once
/// What the libFuzzer targets share (docs/reliability.md#fuzzing): bytes written to a file in a
/// private temporary folder, the build's own plugins, and the contract every target checks: bad
/// input ends in millsim's InputError (exit code 2) or NumericalError (3), never in another
/// exception, a crash, or a sanitizer report.
#include <millsim/error.hpp>
#include <millsim/registry.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace millsim::fuzz {

/// One folder per fuzzing process, removed at exit (libFuzzer runs inputs one after another). A
/// process that crashes leaves it with the input it crashed on; the process id in its name leads
/// tools/fuzz.sh to that process's sanitizer report.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("millsim-fuzz-" + std::to_string(getpid()) + "-XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    static struct Remover {
      std::filesystem::path dir;
      ~Remover() {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
      }
    } remover{pattern};
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::filesystem::path file = work_dir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return file;
}

/// The plugins next to the kernel library (this build's), loaded once.
inline PluginRegistry& registry() {
  static PluginRegistry* plugins = [] {
    auto* r = new PluginRegistry;
    for (const auto& folder : PluginRegistry::default_search_path()) r->load_folder(folder);
    return r;
  }();
  return *plugins;
}

/// Runs `body` on one input: millsim's input and numerical errors are the expected answers to bad
/// input; anything else escaping is a finding, reported by aborting (libFuzzer keeps the input).
template <class Body>
void expect_clear_errors(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const NumericalError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "millsim fuzz: an input ended in an exception that is not millsim's InputError or "
                         "NumericalError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace millsim::fuzz
