#pragma once
/// Text as one word of a POSIX shell command line (single quotes), for the commands millsim
/// writes or runs: plot scripts, Slurm job scripts.
#include <string>

namespace millsim {

inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace millsim
