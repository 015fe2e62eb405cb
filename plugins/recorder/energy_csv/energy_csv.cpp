// Recorder `energy_csv`: the power and energy bookkeeping of docs/physics.md#power-and-energy-bookkeeping as a time series - drive
// (rotation) power per kinematic body, normal / tangential / sliding dissipation and clamp
// loss, as instantaneous values and as averages over each interval, plus their integrals and
// the spheres' kinetic and potential energy.
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

namespace millsim::plugins {

class EnergyCsv final : public Recorder {
 public:
  explicit EnergyCsv(const PluginArgs& args)
      : schedule_(args.params.number("interval")), table_(args, "energy_csv"), columns_(args.scene) {
    write_row(columns_.names());
  }

  Needs needs() const override { return {.energy = true}; }

  void record(const Scene&, const ContactList&, const StepContext& step) override {
    if (step.energy == nullptr || !schedule_.due(step)) return;
    write_row(columns_.values(*step.energy, step.time));
  }

  void finish() override { table_.close(); }

  PluginState save_state() const override { return saved_parts(schedule_, table_, columns_); }
  void restore_state(const PluginState& state) override { restore_parts(state, schedule_, table_, columns_); }

 private:
  template <class Row>
  void write_row(const Row& row) {
    std::ostream& out = table_.row();
    for (std::size_t k = 0; k < row.size(); ++k) out << (k ? "," : "") << row[k];
    out << '\n';
    table_.commit();
  }

  RecordSchedule schedule_;
  CsvTable table_;
  EnergyColumns columns_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "energy_csv",
      .summary = "power and energy time series (docs/physics.md#power-and-energy-bookkeeping): drive power per body, dissipation by kind and clamp loss, "
      "instantaneous and averaged over each interval, with their integrals and the kinetic and potential energy",
      .params = table_recorder_params("energy.csv", 10),
      .create = &make_plugin<EnergyCsv>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
