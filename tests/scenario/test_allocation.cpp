// No heap allocation per step once a simulation runs: every operator new of the process (kernel
// and plugin libraries included: this executable's replacement is the one the dynamic linker
// binds) is counted while steps are taken. Its own executable, so no other test pays the counter.
#include "../support.hpp"

#include <millsim/simulation.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include <omp.h>

namespace {
std::atomic<long long> allocations{0};
}

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace test_support;
using namespace millsim;

TEST_CASE("a running simulation allocates nothing per step", "[allocation]") {
  // packed-drum's 5000 balls, here touching without overlap, settle in the turning drum under ten
  // times gravity (quickly, to a dense bed): thousands of contacts, every parallel path taken,
  // Verlet lists of pairs and facets rebuilt now and then; energy bookkeeping on. A stretch of
  // steps is run, then run again from its saved start: the second pass needs no buffer larger
  // than the first had, so any allocation in it is one made per step.
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path scene = source_dir / "scenarios" / "examples" / "packed-drum.yaml";
  Scenario scenario = load_scenario(
      scene, {"recorders=[{type: energy_csv, interval: 1.0}]", "bodies.0.spacing=0.01", "gravity=[0, 0, -100]", "time.end=1"},
      registry);
  const fs::path dir = scratch_dir("allocation");
  Simulation simulation(scenario, registry, dir);
  simulation.run(2000);
  write_state_file(dir / "start.h5", simulation);
  simulation.run(150);
  read_state_file(dir / "start.h5", simulation);
  int steps_allocating = 0;
  long long total = 0;
  for (int k = 0; k < 150; ++k) {
    const long long before = allocations.load();
    simulation.step();
    const long long made = allocations.load() - before;
    total += made;
    if (made > 0) ++steps_allocating;
  }
  INFO(threads << " thread(s): " << total << " allocations in " << steps_allocating << " of 150 steps, "
               << simulation.contacts().size() << " contacts");
  CHECK(simulation.contacts().size() > 4096);
  CHECK(steps_allocating == 0);
}
