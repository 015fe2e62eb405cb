// Results do not depend on the thread count: the same scenario with 1 and 2 threads writes
// byte-identical outputs (detection in fixed sphere ranges, per-contact forces, serial gather).
#include "../support.hpp"

#include <catch2/catch.hpp>

using namespace test_support;

TEST_CASE("1 and 2 threads give bitwise identical results", "[threads]") {
  // 5000 balls packed slightly overlapping in a turning drum: thousands of contacts from the
  // first step, enough for every parallel loop to run in parallel.
  const fs::path dir = scratch_dir("threads");
  const fs::path scene = source_dir / "scenarios" / "examples" / "packed-drum.yaml";
  const std::string recorders = " --set 'recorders=[{type: sphere_csv, interval: 0.001, precision: 17}, "
                                "{type: energy_csv, interval: 0.001, precision: 17}]'"
                                " --set detector.reorder_every=70";  // spheres reordered four times too
  std::string outputs[2];
  for (int threads : {1, 2}) {
    const fs::path out = dir / ("out" + std::to_string(threads));
    auto r = run(cli + " run '" + scene.string() + "' -q -o '" + out.string() + "' --threads " +
                 std::to_string(threads) + recorders);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    outputs[threads - 1] = read_text(out / "spheres.csv") + read_text(out / "energy.csv");
    const std::string summary = read_text(out / "summary.json");
    CHECK(summary.find("\"threads\": " + std::to_string(threads)) != std::string::npos);
    CHECK(summary.find("\"balls\": 5000") != std::string::npos);
  }
  CHECK(outputs[0].size() > 1000000);
  const std::string summary = read_text(dir / "out1" / "summary.json");
  const auto at = summary.find("\"contacts_final\": ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stoll(summary.substr(at + 18)) > 4096);  // the parallel paths were taken
  CHECK(outputs[0] == outputs[1]);
}
