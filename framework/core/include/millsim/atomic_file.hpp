#pragma once
/// Files a reader never sees half-written: written to `<file>.part`, flushed to the disk, then
/// renamed over the file (a rename within a folder is atomic), so that a file on disk is either
/// the old one or the whole new one whatever moment a run is killed at (docs/reliability.md).
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace millsim {

/// Flushes a written file (or a folder's entries) to the disk.
inline void sync_to_disk(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;  // nothing to flush (e.g. a folder this process may not open)
  ::fsync(fd);
  ::close(fd);
}

/// `writer(temporary)` writes the file under a temporary name; then it replaces `file`.
template <class Writer>
void write_atomically(const std::filesystem::path& file, Writer&& writer) {
  const std::filesystem::path temporary = file.string() + ".part";
  writer(temporary);
  sync_to_disk(temporary);
  std::filesystem::rename(temporary, file);
  sync_to_disk(file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

inline void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  write_atomically(file, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary);
    out << text;
    out.flush();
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
