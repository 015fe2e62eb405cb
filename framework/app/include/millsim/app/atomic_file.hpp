#pragma once
/// Files a reader never sees half-written: written to `<file>.part`, then renamed over the file.
#include <filesystem>
#include <string>

namespace millsim {

template <class Writer>
void write_atomically(const std::filesystem::path& file, Writer&& writer) {
  const std::filesystem::path temporary = file.string() + ".part";
  writer(temporary);
  std::filesystem::rename(temporary, file);
}

}  // namespace millsim
