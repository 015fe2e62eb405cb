/// The state reader: HDF5 bytes (via a temporary file) read into the drum example's scene, as
/// `initial_state` and `--resume` read them.
#include "fuzz_tree.hpp"

#include <millsim/app/scenario_file.hpp>
#include <millsim/app/state_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  static const Scenario drum = load_scenario(fuzz::scenario_dir() / "drum.yaml", {}, fuzz::registry());
  const std::filesystem::path file = fuzz::write_input(data, size, "input.h5");
  Scene scene = drum.scene;
  fuzz::expect_clear_errors([&] { read_state(file, scene); });
  return 0;
}
