/// The state reader: HDF5 bytes (via a temporary file) read into the drum example's scene, as
/// `initial_state` and `--resume` read them.
#include "fuzz_tree.hpp"

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/files/state_file.hpp>

#include <hdf5.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  static const Scenario drum = load_scenario(fuzz::scenario_dir() / "drum.yaml", {}, fuzz::registry());
  const std::filesystem::path file = fuzz::write_input(data, size, "input.h5");
  Scene scene = drum.scene;
  fuzz::expect_clear_errors([&] { read_state(file, scene); });
  // every error path closes what it opened: a leaked identifier would keep the file open in HDF5
  if (const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); open != 0) {
    const auto count = [](unsigned type) { return static_cast<ssize_t>(H5Fget_obj_count(H5F_OBJ_ALL, type)); };
    std::fprintf(stderr, "millsim fuzz: the input left %zd HDF5 objects open (files %zd, datasets %zd, groups %zd, "
                         "datatypes %zd, attributes %zd)\n", open, count(H5F_OBJ_FILE), count(H5F_OBJ_DATASET),
                 count(H5F_OBJ_GROUP), count(H5F_OBJ_DATATYPE), count(H5F_OBJ_ATTR));
    std::abort();
  }
  return 0;
}
