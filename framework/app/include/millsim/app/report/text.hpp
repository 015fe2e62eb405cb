#pragma once
/// Numbers and lists as millsim's messages and reports write them.
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace millsim {

/// A number as short as its value allows (2.5, not 2.500000), to `digits` significant digits.
inline std::string short_number(double value, int digits = 6) {
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

/// The lines joined with `separator`.
inline std::string joined(const std::vector<std::string>& lines, const std::string& separator = "; ") {
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "" : separator) + line;
  return out;
}

}  // namespace millsim
