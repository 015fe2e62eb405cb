// What computed a run (millsim/app/run/provenance.hpp): file hashes that follow a file's bytes,
// and the comparison of a recorded library map with the libraries of now, for records of every
// age: none at all, a role not used before, a rebuilt library, another library, one no longer used.
#include "../support.hpp"

#include <millsim/app/run/provenance.hpp>
#include <millsim/app/wear/wear_units.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <iomanip>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

TEST_CASE("a file's hash follows its bytes, and is its FNV-1a", "[unit][provenance]") {
  const fs::path dir = scratch_dir("provenance_hash");
  write_text(dir / "lib.so", "abc");
  // FNV-1a 64 of "abc" then the separator byte 0xff, computed here step by step
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : std::string("abc\xff")) h = (h ^ c) * 1099511628211ull;
  std::ostringstream expected;
  expected << std::hex << std::setw(16) << std::setfill('0') << h;
  CHECK(file_hash(dir / "lib.so") == expected.str());
  const std::string before = file_hash(dir / "lib.so");
  std::ofstream(dir / "lib.so", std::ios::app) << "d";  // a rebuild: other bytes
  CHECK(file_hash(dir / "lib.so") != before);
  CHECK(file_hash(dir / "none.so") == "missing");
}

TEST_CASE("library changes are named for every kind of record, a missing one included", "[unit][provenance]") {
  const std::vector<LibraryHash> now{{"libmillsim", "/opt/lib/libmillsim.so", "1111"},
                                     {"wear impact_power", "/home/me/build/impact_power.so", "2222"}};
  const YAML::Node same = libraries_node(now);  // as run.yaml writes it, read through a const node
  CHECK(library_changes(same, now).empty());
  const YAML::Node older = YAML::Load("{scenario: drum.yaml}");  // a run.yaml of a millsim before the record
  CHECK_THAT(joined(library_changes(older["libraries"], now)), Contains("no record of the libraries"));
  const YAML::Node recorded = YAML::Load("{plugin_api_version: " + std::to_string(plugin_api_version) +
                                         ", libmillsim: {path: /opt/lib/libmillsim.so, hash: '0000'},"
                                         " recorder energy_csv: {path: /opt/energy.so, hash: '3333'}}");
  const std::string changes = joined(library_changes(recorded, now));
  CHECK_THAT(changes, Contains("libmillsim: rebuilt (/opt/lib/libmillsim.so)"));
  CHECK_THAT(changes, Contains("wear impact_power: not used before (/home/me/build/impact_power.so)"));
  CHECK_THAT(changes, Contains("recorder energy_csv: used then, not now"));
  const YAML::Node moved = YAML::Load("{plugin_api_version: 3, libmillsim: {path: /elsewhere.so, hash: '9'},"
                                      " wear impact_power: {path: /home/me/build/impact_power.so, hash: '2222'}}");
  const std::string other = joined(library_changes(moved, now));
  CHECK_THAT(other, Contains("plugin API version 3 then, " + std::to_string(plugin_api_version) + " now"));
  CHECK_THAT(other, Contains("libmillsim: another library (/opt/lib/libmillsim.so)"));
  CHECK_THAT(other, !Contains("wear impact_power"));
}

TEST_CASE("a wear model's units follow from its value unit", "[unit][wear]") {
  // an energy: W/m^2 and m^2/N; any other value u: u/(m^2 s) and m^3/u (K x rate is m/s)
  CHECK(wear_units("J").rate == "W/m^2");
  CHECK(wear_units("N m").constant == "m^2/N");
  CHECK(wear_units("J").rate_suffix == "W_m2");
  const WearUnits impacts = wear_units("impacts");
  CHECK(impacts.rate == "impacts/(m^2 s)");
  CHECK(impacts.constant == "m^3/impacts");
  CHECK(impacts.rate_suffix == "impacts_per_m2_s");
  CHECK(impacts.constant_suffix == "m3_per_impacts");
  CHECK(wear_units("mm^3").rate_suffix == "mm_3_per_m2_s");
  CHECK(wear_units("").value == "1");
}
