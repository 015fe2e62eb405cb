/// Study files: a multi-step wear study or a sweep (structure, variants' names and keys; the
/// variants' scenarios go through the scenario loader, fuzzed by fuzz_scenario).
#include "fuzz_tree.hpp"

#include <millsim/app/sweep/sweep.hpp>
#include <millsim/app/study/wear_study.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  fuzz::scenario_dir();
  const std::filesystem::path file = fuzz::write_input(data, size, "scenarios/fuzz/input.yaml");
  fuzz::expect_clear_errors([&] {
    if (is_sweep_file(file)) read_sweep(file, {}, fuzz::registry());
    else read_wear_study(file, {}, fuzz::registry());
  });
  return 0;
}
