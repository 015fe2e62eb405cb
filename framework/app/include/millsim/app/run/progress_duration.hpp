#pragma once
// The ETA text of a run's progress lines, and its reading back by the sweep (not installed):
// one place for the format, so that the sweep reads what a run writes.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>

namespace millsim {

/// "1h02m", "12m53s" or "51s"; "?" for a negative or non-finite time.
inline std::string format_duration(double seconds) {
  std::ostringstream out;
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  if (s >= 3600) out << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else if (s >= 60) out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  else out << s << "s";
  return out.str();
}

/// The seconds at the start of TEXT in format_duration's form, or -1 ("?", a damaged number).
inline double parse_duration(const char* text) {
  int a = 0, b = 0;
  char unit = 0;
  if (std::sscanf(text, "%6dh%2dm", &a, &b) == 2) return 3600.0 * a + 60.0 * b;
  if (std::sscanf(text, "%6dm%2ds", &a, &b) == 2) return 60.0 * a + b;
  if (std::sscanf(text, "%6d%c", &a, &unit) == 2 && unit == 's') return a;
  return -1.0;
}

}  // namespace millsim
