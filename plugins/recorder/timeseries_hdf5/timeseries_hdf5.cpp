// Recorder `timeseries_hdf5`: the power and energy bookkeeping of docs/physics.md#power-and-energy-bookkeeping and the centre of
// gravity as HDF5 time series (one 1-D dataset per quantity, SI units in each name), the same
// values energy_csv and centre_of_gravity_csv write, in one file for analysis tools (h5py,
// MATLAB, ParaView). Rows are kept in memory and written at the end (a 5 s run sampled every
// 0.01 s is 500 rows), with no object timestamps: the same run gives the same bytes.
#include <millsim/atomic_file.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

#include <map>

namespace millsim::plugins {

class TimeseriesHdf5 final : public Recorder {
 public:
  explicit TimeseriesHdf5(const PluginArgs& args)
      : schedule_(args.params.number("interval")), file_(args.output_dir / args.params.string("file")),
        energy_(args.scene) {}

  Needs needs() const override { return {.energy = true}; }

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    if (step.energy == nullptr || !schedule_.due(step)) return;
    const std::vector<double>& values = energy_.values(*step.energy, step.time);
    for (std::size_t k = 0; k < values.size(); ++k) columns_[energy_.names()[k]].push_back(values[k]);
    const Vec3 centre = centre_of_gravity(scene.spheres).first;
    columns_["centre_of_gravity_x_m"].push_back(centre.x());
    columns_["centre_of_gravity_y_m"].push_back(centre.y());
    columns_["centre_of_gravity_z_m"].push_back(centre.z());
  }

  void finish() override {
    write_atomically(file_, [&](const std::filesystem::path& temporary) {
      H5File h5 = H5File::create(temporary);
      h5.set_attribute("/", "format", std::string("millsim-timeseries"));
      for (const auto& [name, values] : columns_) h5.write("/" + name, values);
    });
  }

  // the rows so far are the state: the file is written at the end
  PluginState save_state() const override {
    PluginState state;
    schedule_.save(state);
    energy_.save(state);
    for (const auto& [name, values] : columns_) state["column:" + name] = values;
    return state;
  }
  void restore_state(const PluginState& state) override {
    schedule_.restore(state);
    energy_.restore(state);
    columns_.clear();
    for (const auto& [name, values] : state)
      if (name.rfind("column:", 0) == 0) columns_[name.substr(7)] = values;
  }

 private:
  RecordSchedule schedule_;
  std::filesystem::path file_;
  EnergyColumns energy_;
  std::map<std::string, std::vector<double>> columns_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "timeseries_hdf5",
      .summary = "HDF5 time series of the power and energy bookkeeping (energy_csv's columns) and the centre of gravity, one "
      "dataset per quantity, written at the end",
      .params = {ParamSpec::number("interval", "s", "time between records (the first is at the start)").positive(),
       ParamSpec::string("file", "file name in the output folder").with_default("timeseries.h5")},
      .create = &make_plugin<TimeseriesHdf5>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
