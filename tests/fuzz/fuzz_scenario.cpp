/// Scenario loader and validator: YAML text in, a Scenario or InputError diagnostics out.
#include "fuzz_tree.hpp"

#include <millsim/app/files/scenario_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clear_errors([&] {
    load_scenario_text(text, "input.yaml", {}, fuzz::registry(), fuzz::scenario_dir());
  });
  return 0;
}
