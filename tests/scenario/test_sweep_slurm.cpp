// A sweep on a real Slurm (docs/sweeps.md#slurm): the one-node Slurm that tools/slurm/local-slurm.sh
// starts (tools/test.sh does, as root, and sets MILLSIM_REQUIRE_SLURM=1 so that a missing Slurm
// fails instead of skipping).
#include "../support.hpp"

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <thread>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

bool slurm_up() {
  const std::string state = run("timeout 10 sinfo -h -o %T").output;
  return state.find("idle") != std::string::npos || state.find("mixed") != std::string::npos ||
         state.find("allocated") != std::string::npos;
}

std::string status_of(const fs::path& out, const std::string& variant) {
  const fs::path record = out / "variants" / variant / "variant.json";
  return fs::exists(record) ? YAML::LoadFile(record.string())["status"].as<std::string>("") : "";
}

}  // namespace

TEST_CASE("a sweep submitted to Slurm runs as a job array and lands in the local layout", "[slurm]") {
  if (!slurm_up()) {
    if (std::getenv("MILLSIM_REQUIRE_SLURM") != nullptr) FAIL("no Slurm answers sinfo (tools/slurm/local-slurm.sh start)");
    WARN("skipped: no Slurm here (tools/slurm/local-slurm.sh start, as root, starts one)");
    return;
  }
  const fs::path dir = scratch_dir("sweep_slurm");
  const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";
  write_text(dir / "sweep.yaml", "study:\n  type: sweep\n  name: on-slurm\n  base: " + drum.string() +
                                     "\n  set: [time.end=0.1]\n  grid: {contact.mu: [0.3, 0.6]}\n"
                                     "  variants: [{name: blows-up, contact.kn: 1.0e9, contact.restitution: 1, time.dt: 1.0e-3}]\n"
                                     "  slurm: {options: [--time=00:05:00]}\n");
  const std::string command = "cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out --threads 1 --slurm";

  const auto emitted = run(command + " --emit-only --sbatch=--nice=10");
  REQUIRE(emitted.exit_code == 0);
  CHECK_THAT(emitted.output, Contains("not submitted (--emit-only)"));
  const std::string array = read_text(dir / "out" / "slurm" / "array.sbatch");
  CHECK_THAT(array, Contains("#SBATCH --array=0-2") && Contains("#SBATCH --time=00:05:00") && Contains("#SBATCH --nice=10"));
  CHECK_FALSE(fs::exists(dir / "out" / "variants"));

  const auto submitted = run(command);
  REQUIRE(submitted.exit_code == 0);
  CHECK_THAT(submitted.output, Contains("submitted: variant array job") && Contains("submitted: report job"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(150);
  while (!fs::exists(dir / "out" / "report.md") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::seconds(1));
  REQUIRE(fs::exists(dir / "out" / "report.md"));  // the report job ran after the array
  CHECK(status_of(dir / "out", "mu=0.3") == "ok");
  CHECK(status_of(dir / "out", "mu=0.6") == "ok");
  CHECK(status_of(dir / "out", "blows-up") == "failed");
  CHECK_THAT(read_text(dir / "out" / "report.md"), Contains("2 ok, 1 failed, 0 not run or interrupted"));

  // the same file run locally afterwards finds the cluster's results and reruns only the failed one
  const auto local = run("cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out --threads 1");
  CHECK_THAT(local.output, Contains("2 done before, 1 to run"));
}
