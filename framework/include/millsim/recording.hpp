#pragma once
/// Helpers for recorder plugins that write tables at a record interval.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <string>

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
