#include "../support.hpp"

#include <millsim/geometry.hpp>
#include <millsim/registry.hpp>
#include <millsim/simulation.hpp>
#include <millsim/verlet_detector.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

using namespace millsim;
using namespace test_support;

namespace {

using ContactKey = std::tuple<int, int, int, int, long long>;  // kind, a, body, b, overlap in nm

std::set<ContactKey> contacts_of(const std::string& detector, Scenario& s, PluginRegistry& registry) {
  Params params = s.detector.params;
  PluginArgs args{params, s.scene, source_dir, scratch_dir("detectors")};
  auto d = registry.create<Detector>(PluginKind::detector, detector, args);
  ContactList contacts;
  d->detect(s.scene, contacts);
  std::set<ContactKey> keys;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (contacts.kind[k] == ContactKind::sphere_sphere) REQUIRE(s.scene.spheres.id[contacts.a[k]] < s.scene.spheres.id[contacts.b[k]]);
    keys.emplace(static_cast<int>(contacts.kind[k]), contacts.a[k], contacts.body[k], contacts.b[k],
                 std::llround(contacts.overlap[k] * 1e9));
  }
  REQUIRE(keys.size() == contacts.size());  // no contact twice
  return keys;
}

Scenario random_cloud(PluginRegistry& registry, bool periodic, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coordinate(-0.1, 0.1);
  std::string positions;
  for (int i = 0; i < 400; ++i) {
    positions += (i ? ", [" : "[") + std::to_string(coordinate(random)) + ", " +
                 std::to_string(0.5 * coordinate(random)) + ", " + std::to_string(coordinate(random)) + "]";
  }
  std::string yaml = R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: 0.008, positions: [)" + positions + R"(]}
  - {type: mesh, material: steel, cylinder: {radius: 0.1, length: 0.1, segments: 40, rows: 3},
     motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, 0, -0.09], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
checks: {spheres_inside_turning_meshes: false}   # spheres on both sides of the cylinder's facets
)";
  if (periodic) yaml += "periodic: {axis: y, low: -0.05, high: 0.05}\n";
  Scenario s = load_scenario_text(yaml, "cloud.yaml", {}, registry, source_dir);
  s.scene.time = 0.37;  // the liner has turned
  if (periodic)
    for (auto& x : s.scene.spheres.x) x.y() = wrap_periodic(x.y(), -0.05, 0.1);
  return s;
}

}  // namespace

TEST_CASE("grid and sweep and prune find exactly the contacts brute force finds", "[detectors]") {
  const std::string detector = GENERATE("grid", "sweep_and_prune");
  PluginRegistry registry;
  load_plugins(registry);
  for (bool periodic : {false, true}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      Scenario s = random_cloud(registry, periodic, seed);
      // the third seed's spheres in three sizes, 1:2:3 (a mill charge of several sizes)
      if (seed == 3u)
        for (std::size_t i = 0; i < s.scene.spheres.size(); ++i) s.scene.spheres.r[i] = 0.004 * static_cast<double>(1 + i % 3);
      // the second seed's spheres shuffled in memory, as the kernel's reordering leaves them:
      // ids no longer follow indices, and a pair's a is still the sphere of the smaller id
      if (seed == 2u) {
        std::vector<std::uint32_t> order(s.scene.spheres.size());
        std::iota(order.begin(), order.end(), 0u);
        std::shuffle(order.begin(), order.end(), std::mt19937(seed));
        Spheres scratch;
        s.scene.spheres.permute(order, scratch);
      }
      const auto reference = contacts_of("brute_force", s, registry);
      const auto found = contacts_of(detector, s, registry);
      INFO(detector << ", periodic " << periodic << ", seed " << seed << ": " << reference.size() << " contacts");
      CHECK(reference.size() > 100);
      CHECK(found == reference);
    }
  }
}

TEST_CASE("the Verlet lists miss no contact while spheres and the liner move", "[detectors]") {
  const std::string detector = GENERATE("grid", "sweep_and_prune");
  PluginRegistry registry;
  load_plugins(registry);
  for (const std::string periodic : {"", "periodic: {axis: y, low: -0.02, high: 0.02}\n"}) {
    Scenario s = load_scenario_text(R"(
materials: {steel: {density: 7640}}
time: {dt: 2.0e-5, end: 1.0}
bodies:
  - {type: lattice, material: steel, radius: 0.005, low: [-0.09, -0.02, -0.09], high: [0.09, 0.02, 0.03],
     cylinder_radius: 0.095, jitter: 0.04, count: 300}
  - {type: mesh, material: steel, cylinder: {radius: 0.1, length: 0.04, segments: 48, rows: 2},
     motion: {axis: [0, 1, 0], rpm: -60}}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.75}
)" + periodic, "verlet.yaml", {"detector={type: " + detector + ", skin: 0.002}"}, registry, source_dir);
    if (periodic.empty()) {
      s.scene.planes.push_back({});
      s.scene.planes.back().point = Vec3(0, -0.02, 0);
      s.scene.planes.back().normal = Vec3(0, 1, 0);
    }
    Diagnostics diagnostics;
    Params brute_params = BlockValidator(s.context, diagnostics)
                              .validate(YAML::Node(YAML::NodeType::Map), "detector",
                                        registry.info(PluginKind::detector, "brute_force").params);
    PluginArgs args{brute_params, s.scene, source_dir, scratch_dir("verlet")};
    auto brute = registry.create<Detector>(PluginKind::detector, "brute_force", args);
    Simulation sim(s, registry, scratch_dir("verlet"));
    int compared = 0;
    for (int k = 0; k < 6000; ++k) {
      ContactList reference;
      const bool check = k % 20 == 0;
      if (check) brute->detect(sim.scene(), reference);
      sim.step();
      if (!check) continue;
      auto keys = [](const ContactList& list) {
        std::set<ContactKey> out;
        for (std::size_t c = 0; c < list.size(); ++c)
          out.emplace(static_cast<int>(list.kind[c]), list.a[c], list.body[c], list.b[c],
                      std::llround(list.overlap[c] * 1e9));
        return out;
      };
      const auto expected = keys(reference), found = keys(sim.contacts());
      REQUIRE(found == expected);
      compared += static_cast<int>(expected.size());
    }
    CHECK(compared > 5000);  // plenty of contacts were compared
  }
}

TEST_CASE("grid and sweep and prune give bitwise the same run", "[detectors]") {
  // the same candidates in the same order: the same contact list, step after step
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";
  Scenario with_grid = load_scenario(drum, {"recorders=[]", "detector.type=grid"}, registry);
  Scenario with_sap = load_scenario(drum, {"recorders=[]", "detector.type=sweep_and_prune"}, registry);
  Simulation a(with_grid, registry, scratch_dir("same_run_grid"));
  Simulation b(with_sap, registry, scratch_dir("same_run_sap"));
  std::size_t contacts = 0;
  for (int k = 0; k < 20000; ++k) {
    a.step();
    b.step();
    contacts += a.contacts().size();
    if (k % 100 != 0) continue;
    INFO("step " << k);
    REQUIRE(a.contacts().a == b.contacts().a);
    REQUIRE(a.contacts().b == b.contacts().b);
    REQUIRE(with_grid.scene.spheres.x == with_sap.scene.spheres.x);
  }
  CHECK(contacts > 100000);
  CHECK(with_grid.scene.spheres.v == with_sap.scene.spheres.v);
}

TEST_CASE("a sphere's facets are listed again on its own, once it has moved a skin in the mesh's frame", "[detectors]") {
  const std::string detector = GENERATE("grid", "sweep_and_prune");
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = random_cloud(registry, false, 3u);
  Params params = s.detector.params;
  PluginArgs args{params, s.scene, source_dir, scratch_dir("facet_rows")};
  auto plugin = registry.create<Detector>(PluginKind::detector, detector, args);
  auto* verlet = dynamic_cast<VerletDetector*>(plugin.get());
  REQUIRE(verlet != nullptr);
  const double skin = verlet->skin();
  Spheres& spheres = s.scene.spheres;
  const int n = static_cast<int>(spheres.size());
  auto detect_and_compare = [&] {
    ContactList found;
    plugin->detect(s.scene, found);
    INFO(detector << " at t = " << s.scene.time);
    CHECK(found.size() > 100);
    auto keys = [](const ContactList& list) {
      std::set<ContactKey> out;
      for (std::size_t c = 0; c < list.size(); ++c)
        out.emplace(static_cast<int>(list.kind[c]), list.a[c], list.body[c], list.b[c], std::llround(list.overlap[c] * 1e9));
      return out;
    };
    CHECK(keys(found) == contacts_of("brute_force", s, registry));
  };
  detect_and_compare();
  REQUIRE(verlet->facet_rows_listed() == n);  // every sphere at the start
  const Mesh& liner = s.scene.meshes.at(0);
  const Eigen::Isometry3d at_start = liner.motion.pose(s.scene.time).inverse();
  std::vector<Vec3> q_listed(spheres.x.size());  // each sphere's centre in the liner's frame at its listing
  for (int i = 0; i < n; ++i) q_listed[i] = at_start * spheres.x[i];
  // one sphere moved one and a half skins, the others a tenth: only its row is listed again
  // (the pairs are, all of them: the two largest moves add up to more than the skin)
  for (int i = 0; i < n; ++i) spheres.x[i].x() += (i == 7 ? 1.5 : 0.1) * skin;
  detect_and_compare();
  CHECK(verlet->facet_rows_listed() == n + 1);
  q_listed[7] = at_start * spheres.x[7];
  // the liner turns: a sphere is listed again once its centre has moved a skin in the liner's frame
  std::int64_t expected = verlet->facet_rows_listed();
  for (double turn_time : {0.0003, 0.0012, 0.004, 0.02}) {
    s.scene.time += turn_time;
    const Eigen::Isometry3d to_mesh = liner.motion.pose(s.scene.time).inverse();
    int moved_far = 0;
    for (int i = 0; i < n; ++i)
      if ((to_mesh * spheres.x[i] - q_listed[i]).norm() > skin) {
        ++moved_far;
        q_listed[i] = to_mesh * spheres.x[i];
      }
    expected += moved_far;
    detect_and_compare();
    INFO("turned for " << turn_time << " s: " << moved_far << " spheres moved a skin");
    CHECK(verlet->facet_rows_listed() == expected);
    if (turn_time == 0.02) CHECK(moved_far > n / 4);
  }
}

TEST_CASE("a sphere's facets are listed again when its periodic shift has turned a skin in the mesh's frame", "[detectors]") {
  // a mesh turning about another axis than the periodic one turns the spheres' periodic shifts
  // in its frame: an image then moves there by the sphere's own move plus L |R^T e - R0^T e|
  // (a mill turns about its periodic axis, where this is zero)
  const std::string detector = GENERATE("grid", "sweep_and_prune");
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario_text(R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 1.0}
bodies:
  - {type: lattice, material: steel, radius: 0.008, low: [-0.06, -0.05, -0.06], high: [0.06, 0.05, 0.06], count: 200}
  - {type: mesh, material: steel, cylinder: {radius: 0.1, length: 0.1, segments: 40, rows: 3},
     motion: {axis: [0, 0, 1], rpm: 30}}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
periodic: {axis: y, low: -0.05, high: 0.05}
checks: {spheres_inside_turning_meshes: false}
)", "turning.yaml", {}, registry, source_dir);
  Params params = s.detector.params;
  PluginArgs args{params, s.scene, source_dir, scratch_dir("turning_shift")};
  auto plugin = registry.create<Detector>(PluginKind::detector, detector, args);
  auto* verlet = dynamic_cast<VerletDetector*>(plugin.get());
  REQUIRE(verlet != nullptr);
  const double skin = verlet->skin(), period = 0.1;
  const Spheres& spheres = s.scene.spheres;
  const int n = static_cast<int>(spheres.size());
  const Mesh& liner = s.scene.meshes.at(0);
  auto to_mesh = [&] { return liner.motion.pose(s.scene.time).inverse(); };
  ContactList contacts;
  plugin->detect(s.scene, contacts);
  REQUIRE(verlet->facet_rows_listed() == n);
  std::vector<Vec3> q_listed(spheres.size()), axis_listed(spheres.size());
  for (int i = 0; i < n; ++i) {
    q_listed[i] = to_mesh() * spheres.x[i];
    axis_listed[i] = to_mesh().linear() * Vec3::UnitY();
  }
  std::int64_t expected = n;
  int decided_by_the_turn = 0;  // spheres the turn alone sends to a new listing
  for (int k = 0; k < 12; ++k) {
    s.scene.time += 0.0015;  // 0.0047 rad a time: L times it is a quarter of the skin
    const Eigen::Isometry3d now = to_mesh();
    const Vec3 axis_now = now.linear() * Vec3::UnitY();
    for (int i = 0; i < n; ++i) {
      const double own = (now * spheres.x[i] - q_listed[i]).norm();
      const double turn = period * (axis_now - axis_listed[i]).norm();
      if (own + turn <= skin) continue;
      ++expected;
      decided_by_the_turn += own <= skin;
      q_listed[i] = now * spheres.x[i];
      axis_listed[i] = axis_now;
    }
    contacts.clear();
    plugin->detect(s.scene, contacts);
    INFO(detector << ", turn " << k);
    REQUIRE(verlet->facet_rows_listed() == expected);
  }
  CHECK(decided_by_the_turn > n / 4);
}

