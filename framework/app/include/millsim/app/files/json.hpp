#pragma once
// JSON text for the files the kernel writes (summary.json, report.json): strings escaped,
// numbers with 12 significant digits, non-finite numbers as null.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace millsim {

inline std::string json_string(const std::string& text) {
  std::ostringstream out;
  out << '"';
  for (char c : text) {
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out << "\\u" << std::hex << std::setw(4) << std::setfill('0')
                                                     << static_cast<int>(c) << std::dec;
        else out << c;
    }
  }
  out << '"';
  return out.str();
}

inline std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::setprecision(12) << value;
  return out.str();
}

}  // namespace millsim
