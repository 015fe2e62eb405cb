// Recorder `centre_of_gravity_csv`: the charge's centre of gravity (mass-weighted mean position
// of the spheres) as a time series - the quantity a pseudo-steady state is detected from and
// whose window average runs at different settings are compared by.
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

namespace millsim::plugins {

class CentreOfGravityCsv final : public Recorder {
 public:
  explicit CentreOfGravityCsv(const PluginArgs& args)
      : schedule_(args.params.number("interval")), table_(args, "centre_of_gravity_csv") {
    table_.row() << "time_s,x_m,y_m,z_m,mass_kg\n";
    table_.commit();
  }

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    if (!schedule_.due(step)) return;
    const auto [centre, mass] = centre_of_gravity(scene.spheres);
    table_.row() << step.time << ',' << centre.x() << ',' << centre.y() << ',' << centre.z() << ',' << mass << '\n';
    table_.commit();
  }

  void finish() override { table_.close(); }

  PluginState save_state() const override { return saved_parts(schedule_, table_); }
  void restore_state(const PluginState& state) override { restore_parts(state, schedule_, table_); }

 private:
  RecordSchedule schedule_;
  CsvTable table_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "centre_of_gravity_csv",
      .summary = "the spheres' centre of gravity (mass-weighted mean position) and total mass as a time series",
      .params = table_recorder_params("centre_of_gravity.csv", 10),
      .create = &make_plugin<CentreOfGravityCsv>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
