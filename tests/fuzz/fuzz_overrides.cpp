/// `--set` override parsing: each input line is one "key.path=value" applied to the drum example,
/// which is then validated as `millsim run --set ...` would.
#include "fuzz_tree.hpp"

#include <millsim/app/files/scenario_file.hpp>

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  std::vector<std::string> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  const std::filesystem::path drum = fuzz::scenario_dir() / "drum.yaml";
  fuzz::expect_clear_errors([&] { load_scenario(drum, overrides, fuzz::registry()); });
  return 0;
}
