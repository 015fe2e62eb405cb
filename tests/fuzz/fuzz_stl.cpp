/// The STL reader (ASCII and binary, through VTK) and the checks a scenario's mesh body gets
/// (degenerate and inconsistently oriented facets, spheres it must enclose).
#include "fuzz_support.hpp"

#include <millsim/app/files/scenario_file.hpp>

namespace {

const char* const scenario = R"(
materials: {steel: {density: 7800}}
time: {dt: 1.0e-5, end: 1.0e-4}
bodies:
  - {type: sphere, material: steel, radius: 0.01, position: [0, 0, 0]}
  - {type: mesh, name: part, material: steel, stl: input.stl, motion: {axis: [0, 1, 0], rpm: 10}}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: 1.0e5, restitution: 0.5, mu: 0.5}
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  fuzz::write_input(data, size, "input.stl");
  fuzz::expect_clear_errors([&] { load_scenario_text(scenario, "stl.yaml", {}, fuzz::registry(), fuzz::work_dir()); });
  return 0;
}
