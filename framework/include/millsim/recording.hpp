#pragma once
/// Helpers for recorder plugins that write tables at a record interval.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <string>
#include <utility>

namespace millsim {

/// Record times at t = 0 and every multiple of an interval, robust to a dt that does not divide
/// the interval (the step nearest each record time records).
class RecordSchedule {
 public:
  explicit RecordSchedule(double interval) : interval_(interval) {}
  bool due(const StepContext& step) {
    if (step.time + 0.5 * step.dt < next_time_) return false;
    next_time_ = (std::floor(step.time / interval_ + 0.5) + 1.0) * interval_;
    return true;
  }

 private:
  double interval_;
  double next_time_ = 0.0;
};

/// Averages of the power terms over each record interval, from the work integrals (so that the
/// mean of a run of intervals is the energy over their duration).
class IntervalAverages {
 public:
  /// The averages since the last call (zero at the first), then starts the next interval.
  PowerTerms next(const EnergyLedger& e, double time) {
    const double span = time - last_time_;
    auto average = [&](double now, double before) { return started_ && span > 0.0 ? (now - before) / span : 0.0; };
    const PowerTerms& w = e.work;
    PowerTerms a;
    a.drive = average(w.drive, last_.drive);
    a.normal = average(w.normal, last_.normal);
    a.tangential = average(w.tangential, last_.tangential);
    a.sliding = average(w.sliding, last_.sliding);
    a.clamp = average(w.clamp, last_.clamp);
    last_ = w;
    last_time_ = time;
    started_ = true;
    return a;
  }

 private:
  PowerTerms last_;
  double last_time_ = 0.0;
  bool started_ = false;
};

/// The spheres' centre of gravity (mass-weighted mean position) and total mass.
inline std::pair<Vec3, double> centre_of_gravity(const Spheres& s) {
  Vec3 moment = Vec3::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    moment += s.m[i] * s.x[i];
    mass += s.m[i];
  }
  return {mass > 0.0 ? Vec3(moment / mass) : Vec3::Zero(), mass};
}

/// The parameters of a table recorder: interval, file name, significant digits.
inline ParamSpecs table_recorder_params(const std::string& default_file, int default_precision) {
  return {ParamSpec::number("interval", "s", "time between records (the first is at t = 0)").positive(),
          ParamSpec::string("file", "file name in the output folder").with_default(default_file),
          ParamSpec::integer("precision", "significant digits")
              .with_default(std::to_string(default_precision))
              .at_least(1)
              .at_most(17)};
}

/// A CSV file in the output folder, opened from a table recorder's `file` and `precision`.
class CsvTable {
 public:
  CsvTable(const PluginArgs& args, const std::string& recorder)
      : recorder_(recorder), path_(args.output_dir / args.params.string("file")), out_(path_) {
    if (!out_) throw InputError(recorder_ + ": cannot write " + path_.string());
    out_ << std::setprecision(static_cast<int>(args.params.integer("precision")));
  }
  std::ofstream& out() { return out_; }
  /// Flushes and closes; throws if anything failed to be written.
  void close() {
    out_.flush();
    if (!out_) throw std::runtime_error(recorder_ + ": error while writing " + path_.string());
    out_.close();
  }

 private:
  std::string recorder_;
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace millsim
