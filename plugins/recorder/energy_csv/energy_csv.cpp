// Recorder `energy_csv`: the power and energy bookkeeping of SPEC 1.3 as a time series - drive
// (rotation) power per kinematic body, normal / tangential / sliding dissipation and clamp
// loss, as instantaneous values and as averages over each interval, plus their integrals and
// the spheres' kinetic and potential energy.
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

namespace millsim::plugins {

class EnergyCsv final : public Recorder {
 public:
  explicit EnergyCsv(const PluginArgs& args) : schedule_(args.params.number("interval")), table_(args, "energy_csv") {
    std::ofstream& out = table_.out();
    out << "time_s,drive_W";
    for (const Mesh& mesh : args.scene.meshes) out << ",drive_" << mesh.name << "_W";
    for (const Plane& plane : args.scene.planes) out << ",drive_" << plane.name << "_W";
    out << ",normal_W,tangential_W,sliding_W,clamp_W,dissipation_W,"
            "drive_avg_W,normal_avg_W,tangential_avg_W,sliding_avg_W,clamp_avg_W,dissipation_avg_W,artificial_avg_W,"
            "drive_J,normal_J,tangential_J,sliding_J,clamp_J,kinetic_J,potential_J\n";
  }

  Needs needs() const override { return {true, false}; }

  void record(const Scene&, const ContactList&, const StepContext& step) override {
    if (step.energy == nullptr || !schedule_.due(step)) return;
    std::ofstream& out = table_.out();
    const EnergyLedger& e = *step.energy;
    const PowerTerms& p = e.power;
    out << step.time << ',' << p.drive;
    for (double d : e.mesh_drive) out << ',' << d;
    for (double d : e.plane_drive) out << ',' << d;
    out << ',' << p.normal << ',' << p.tangential << ',' << p.sliding << ',' << p.clamp << ',' << p.dissipation();
    const PowerTerms& w = e.work;
    const PowerTerms a = averages_.next(e, step.time);
    out << ',' << a.drive << ',' << a.normal << ',' << a.tangential << ',' << a.sliding << ',' << a.clamp << ','
        << a.dissipation() << ',' << a.drive - a.dissipation();
    out << ',' << w.drive << ',' << w.normal << ',' << w.tangential << ',' << w.sliding << ',' << w.clamp << ','
         << e.kinetic << ',' << e.potential << '\n';
  }

  void finish() override { table_.close(); }

 private:
  RecordSchedule schedule_;
  CsvTable table_;
  IntervalAverages averages_;
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<EnergyCsv>(args); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version,
      PluginKind::recorder,
      "energy_csv",
      "power and energy time series (SPEC 1.3): drive power per body, dissipation by kind and clamp loss, "
      "instantaneous and averaged over each interval, with their integrals and the kinetic and potential energy",
      table_recorder_params("energy.csv", 10),
      &create,
      nullptr,
      false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
