#pragma once
/// Files a reader never sees half-written: written to `<file>.part`, then renamed over the file.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace millsim {

template <class Writer>
void write_atomically(const std::filesystem::path& file, Writer&& writer) {
  const std::filesystem::path temporary = file.string() + ".part";
  writer(temporary);
  std::filesystem::rename(temporary, file);
}

inline void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  write_atomically(file, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

/// A whole text file ("" when it cannot be read).
inline std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace millsim
