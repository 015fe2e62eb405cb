#pragma once
/// The units of a wear model's numbers, from the unit of its value (FacetWear::unit: "J", "N m",
/// "impacts", ...): its rate is value per m^2 per s, and the calibration constant K turns a rate
/// into a height-loss rate (m/s), so K is in m^3 per value unit. An energy (J or N m) reads
/// W/m^2 and m^2/N (docs/wear.md#units). Every file, column and message that names a rate or K
/// takes its unit from here.
#include <cctype>
#include <string>

namespace millsim {

struct WearUnits {
  std::string value;            ///< "J"
  std::string rate;             ///< "W/m^2", "impacts/(m^2 s)"
  std::string constant;         ///< "m^2/N", "m^3/impacts"
  std::string rate_suffix;      ///< for column names: "W_m2", "impacts_per_m2_s"
  std::string constant_suffix;  ///< "m2_per_N", "m3_per_impacts"
};

/// A unit as a column-name part: letters and digits kept, anything else one '_'.
inline std::string unit_slug(const std::string& unit) {
  std::string out;
  for (char c : unit) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += c;
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "1" : out;
}

inline WearUnits wear_units(const std::string& value_unit) {
  if (value_unit == "J" || value_unit == "N m") return {value_unit, "W/m^2", "m^2/N", "W_m2", "m2_per_N"};
  const std::string unit = value_unit.empty() ? "1" : value_unit;
  const std::string slug = unit_slug(unit);
  return {unit, unit + "/(m^2 s)", "m^3/" + unit, slug + "_per_m2_s", "m3_per_" + slug};
}

}  // namespace millsim
