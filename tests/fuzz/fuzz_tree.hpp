#pragma once
/// The folder layout the YAML targets read from: the input is written to
/// <work>/scenarios/fuzz/input.yaml, beside links to every shipped scenario, liner profile and
/// data file and to tests/fuzz/seeds/study/, so that the relative paths of the seeds resolve as
/// they do in the repository.
#include "fuzz_support.hpp"

#include <filesystem>

namespace millsim::fuzz {

inline const std::filesystem::path& scenario_dir() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path source = fs::path(MILLSIM_SOURCE_DIR) / "scenarios";
    const fs::path mirror = work_dir() / "scenarios";
    const fs::path here = mirror / "fuzz";
    fs::create_directories(here / "liners");
    for (const auto& item : fs::directory_iterator(source))
      if (item.is_directory()) fs::create_directory_symlink(item.path(), mirror / item.path().filename());
    const fs::path study_seeds = fs::path(MILLSIM_SOURCE_DIR) / "tests/fuzz/seeds/study";
    for (const fs::path& folder : {source / "examples", source / "lab-mill", source / "industrial-wear",
                                   source / "sweeps", study_seeds})
      for (const auto& item : fs::directory_iterator(folder)) {
        const fs::path name = item.path().filename();
        if (name == "liners") {
          for (const auto& liner : fs::directory_iterator(item.path()))
            fs::create_symlink(liner.path(), here / "liners" / liner.path().filename());
        } else if (!fs::exists(fs::symlink_status(here / name))) {
          fs::create_symlink(item.path(), here / name);
        }
      }
    return here;
  }();
  return dir;
}

}  // namespace millsim::fuzz
