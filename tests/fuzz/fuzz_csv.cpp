/// The CSV readers: liner profiles (angle_deg,radius_m), measured wear profiles and the
/// recorders' column files, all from the same bytes.
#include "fuzz_support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/io/csv.hpp>
#include <millsim/app/wear/wear_report.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace millsim;
  const std::filesystem::path file = fuzz::write_input(data, size, "input.csv");
  fuzz::expect_clear_errors([&] {
    const ProfileCurve profile = read_profile_csv(file);
    for (int plates : {1, 8, 36}) ring_problem(profile, plates);
  });
  fuzz::expect_clear_errors([&] { read_measured_loss(file); });
  fuzz::expect_clear_errors([&] { read_csv_columns(file); });
  return 0;
}
