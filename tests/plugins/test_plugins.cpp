// Tiny plugins for the registry tests. One source, several libraries: the macros choose the
// kind, name, declared API version and Eigen alignment of each build.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include <fstream>
#include <vector>

#ifndef TEST_PLUGIN_NAME
#error "define TEST_PLUGIN_NAME"
#endif
#ifndef TEST_PLUGIN_API
#define TEST_PLUGIN_API millsim::plugin_api_version
#endif
#ifndef TEST_PLUGIN_EIGEN_ALIGNMENT
#define TEST_PLUGIN_EIGEN_ALIGNMENT EIGEN_MAX_STATIC_ALIGN_BYTES
#endif

namespace test_plugins {

using namespace millsim;

/// Counts new contacts, so tests can see it ran. Asks for facet shares, or (as
/// test_kinematics) for the contact kinematics.
class TestWear final : public WearModel {
 public:
  explicit TestWear(const PluginArgs&) {}
#if TEST_PLUGIN_KINEMATICS
  Needs needs() const override { return {.contact_kinematics = true}; }
#else
  Needs needs() const override { return {.facet_shares = true}; }
#endif
  void accumulate(const Scene&, const ContactList& contacts, const StepContext&) override {
    for (std::size_t k = 0; k < contacts.size(); ++k) new_contacts_ += contacts.is_new[k];
  }
  // tests read the count as `recorded` (a real model gives seconds there)
  FacetWear facet_wear() const override { return {.unit = "1", .recorded = static_cast<double>(new_contacts_)}; }
  // the count continues across a restart
  PluginState save_state() const override { return {{"new_contacts", {static_cast<double>(new_contacts_)}}}; }
  void restore_state(const PluginState& state) override {
    new_contacts_ = static_cast<long>(state.at("new_contacts").at(0));
  }
  long new_contacts_ = 0;
};

/// Counts, per facet, the contacts that start on it, in a unit that is not an energy
/// ("impacts"): the tests of units that follow a model's value unit.
class TestImpacts final : public WearModel {
 public:
  explicit TestImpacts(const PluginArgs& args) : record_from_(recording_start(args.params, args.scene)) {
    for (const Mesh& mesh : args.scene.meshes) counts_.emplace_back(mesh.facets(), 0.0);
  }
  Needs needs() const override { return {.facet_shares = true}; }
  void accumulate(const Scene&, const ContactList& contacts, const StepContext& step) override {
    if (step.time < record_from_ - 1e-9 * step.dt) return;
    recorded_ += step.dt;
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (contacts.kind[k] == ContactKind::sphere_facet && contacts.is_new[k]) ++counts_[contacts.body[k]][contacts.b[k]];
  }
  FacetWear facet_wear() const override {
    return {.unit = "impacts", .record_from = record_from_, .recorded = recorded_, .value = counts_};
  }

 private:
  double record_from_, recorded_ = 0.0;
  std::vector<std::vector<double>> counts_;
};

/// Moves every vertex by `offset` along z: a smoother tests can check.
class TestSmoother final : public Smoother {
 public:
  explicit TestSmoother(const PluginArgs& args) : offset_(args.params.number("offset")) {}
  void smooth(PlateSurface& plate) override {
    for (auto& v : plate.vertices) v.z() += offset_;
  }
  double offset_;
};

class TestDetector final : public Detector {
 public:
  explicit TestDetector(const PluginArgs&) {}
  void detect(const Scene&, ContactList&) override {}
};

std::unique_ptr<Plugin> create(const PluginArgs& args) {
#if TEST_PLUGIN_KIND_WEAR && TEST_PLUGIN_IMPACTS
  return std::make_unique<TestImpacts>(args);
#elif TEST_PLUGIN_KIND_WEAR
  return std::make_unique<TestWear>(args);
#elif TEST_PLUGIN_KIND_SMOOTHER
  return std::make_unique<TestSmoother>(args);
#else
  return std::make_unique<TestDetector>(args);
#endif
}

#if TEST_PLUGIN_KIND_WEAR
constexpr PluginKind test_kind = PluginKind::wear;
#elif TEST_PLUGIN_KIND_SMOOTHER
constexpr PluginKind test_kind = PluginKind::smoother;
#else
constexpr PluginKind test_kind = PluginKind::detector;
#endif

ParamSpecs test_params() {
#if TEST_PLUGIN_IMPACTS
  return {record_from_spec()};
#elif TEST_PLUGIN_KIND_SMOOTHER
  return {ParamSpec::number("offset", "m", "vertical shift of every vertex").with_default("0.001")};
#else
  return {};
#endif
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{.api_version = TEST_PLUGIN_API,
                                      .kind = test_kind,
                                      .name = TEST_PLUGIN_NAME,
                                      .summary = "test plugin",
                                      .params = test_params(),
                                      .create = &create,
                                      .eigen_alignment = TEST_PLUGIN_EIGEN_ALIGNMENT};
  return plugin_info;
}

}  // namespace test_plugins

#ifndef TEST_PLUGIN_NO_SYMBOL
MILLSIM_PLUGIN(test_plugins::info)
#endif
