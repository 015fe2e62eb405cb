// The subcommands that read finished outputs: report (a run, a study or a sweep), wear (a run's
// wear rates) and real-wear (measured profiles).
#include "cli.hpp"

#include <millsim/app/report/report.hpp>
#include <millsim/app/scene/liner.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/app/sweep/shell.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/app/wear/real_wear.hpp>
#include <millsim/app/wear/wear_report.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <numeric>

namespace millsim::cli {

namespace {

namespace fs = std::filesystem;

struct ReportArguments {
  std::string run_dir, output;
  ReportOptions report;
};

void print_run_report(const Report& r) {
  std::cout << "window " << r.window_start << "-" << r.window_end << " s, " << r.samples << " samples";
  if (r.steady.found) std::cout << " (steady state from " << r.steady.start << " s)";
  std::cout << "\n";
  for (const char* name : {"drive_avg_W", "dissipation_avg_W", "artificial_avg_W"}) {
    auto it = r.power.find(name);
    if (it != r.power.end()) std::cout << "  " << name << " = " << it->second.mean << " +- " << it->second.error << "\n";
  }
  std::cout << "  artificial power " << r.artificial_pct.mean << " +- " << r.artificial_pct.error << " %\n";
  if (r.has_density)
    std::cout << "  shoulder " << r.angles.shoulder_deg << " deg, toe " << r.angles.toe_deg << " deg\n";
  for (const std::string& note : r.notes) std::cout << "  note: " << note << "\n";
  std::cout << "wrote " << (r.output / "report.json").string() << " and report.md\n";
}

/// Steady state, window averages, density and shoulder/toe of a finished run (docs/report.md);
/// a sweep's or a study's own report for their folders.
ExitCode report(ReportArguments a) {
  if (fs::exists(fs::path(a.run_dir) / "sweep_info.yaml")) {
    for (const std::string& line : report_sweep(a.run_dir)) std::cout << line << "\n";
    run_plot_script("plot_sweep.py", shell_quote(a.run_dir), "sweep");
    return ExitCode::ok;
  }
  if (fs::exists(fs::path(a.run_dir) / "study_info.yaml")) {
    for (const std::string& line : report_wear_study(a.run_dir)) std::cout << line << "\n";
    run_plot_script("plot_study.py", shell_quote(a.run_dir));
    return ExitCode::ok;
  }
  a.report.output = a.output;
  print_run_report(make_report(a.run_dir, a.report));
  return ExitCode::ok;
}

struct WearArguments {
  std::string run_dir, output, measured_profiles;
  bool no_plots = false;
};

/// Master plate, spread and convergence of a run's wear outputs, and their plots (docs/wear.md).
ExitCode wear(const WearArguments& a) {
  const WearReport r = make_wear_report(a.run_dir, a.output, a.measured_profiles);
  for (const std::string& line : r.lines) std::cout << "  " << line << "\n";
  std::cout << "wrote " << (r.output / "master_plate.csv").string() << ", master_plate.h5 and convergence.csv\n";
  if (a.no_plots) return ExitCode::ok;
  std::string arguments = shell_quote(r.output.string());
  if (!a.measured_profiles.empty()) arguments += " --measured " + shell_quote((r.output / "measured_loss.csv").string());
  run_plot_script("plot_wear.py", arguments);
  return ExitCode::ok;
}

struct RealWearArguments {
  std::string earlier_profile, later_profile, output_file;
  double hours = 0.0;
  int plates = 36, segments = 35;
};

/// Real height loss per segment between two measured plate profiles (docs/wear.md).
ExitCode real_wear_between(const RealWearArguments& a) {
  const RealWear w = real_wear(read_profile_csv(a.earlier_profile), read_profile_csv(a.later_profile), a.plates,
                               a.segments, a.hours);
  const double sector = 2.0 * std::numbers::pi / a.plates;
  std::ofstream out(a.output_file);
  out << "# real wear from " << a.earlier_profile << " to " << a.later_profile << " over " << a.hours
      << " h (docs/wear.md#real-wear-from-measured-profiles)\n"
      << std::setprecision(10) << "segment,angle_deg,x_nominal_mm,loss_mm,rate_m_s\n";
  for (std::size_t s = 0; s < w.loss.size(); ++s)
    out << s << ',' << w.angle[s] * 180.0 / std::numbers::pi << ',' << nominal_plate_x_mm(w.angle[s], sector) << ','
        << 1e3 * w.loss[s] << ',' << w.rate[s] << '\n';
  if (!out) throw std::runtime_error("cannot write " + a.output_file);
  const auto peak = std::max_element(w.loss.begin(), w.loss.end()) - w.loss.begin();
  const double mean = std::accumulate(w.loss.begin(), w.loss.end(), 0.0) / static_cast<double>(w.loss.size());
  std::cout << "mean loss " << 1e3 * mean << " mm, largest " << 1e3 * w.loss[peak] << " mm at x = "
            << nominal_plate_x_mm(w.angle[peak], sector) << " mm; wrote " << a.output_file << "\n";
  return ExitCode::ok;
}

}  // namespace

Command add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArguments>();
  auto* command = app.add_subcommand("report", "steady state, window averages with standard errors, artificial power, "
                                               "position density, limit contour, shoulder and toe of a run");
  command->add_option("run_dir", a->run_dir, "a run's or a study's output folder")->required()->check(CLI::ExistingDirectory);
  command->add_option("--from", a->report.from, "window start, s (default: the detected steady state)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--to", a->report.to, "window end, s (default: the run's end)")->check(CLI::NonNegativeNumber);
  command->add_option("--band", a->report.band, "width of the band just inside the lifter tips where shoulder and toe "
                                                "are read, m (default: 5 % of the shell radius)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("-o,--output", a->output, "output folder (default: RUN_DIR/report)");
  return {command, [a] { return report(*a); }};
}

Command add_wear_command(CLI::App& app) {
  auto a = std::make_shared<WearArguments>();
  auto* command = app.add_subcommand("wear", "master plate of a run's wear rates (every plate and axial stripe averaged, "
                                             "with spread), convergence per rotation, CSV, HDF5 and PNG plots");
  command->add_option("run_dir", a->run_dir, "a run's output folder (with wear.h5)")->required()->check(CLI::ExistingDirectory);
  command->add_option("-o,--output", a->output, "output folder (default: RUN_DIR/wear)");
  command->add_option("--measured", a->measured_profiles,
                      "measured profiles CSV (e.g. scenarios/industrial-wear/data/duolift_5p8m_profiles.csv): the plots "
                      "show the height loss between its 2383 h and 7060 h profiles beside the rates")
      ->check(CLI::ExistingFile);
  command->add_flag("--no-plots", a->no_plots, "tables only");
  return {command, [a] { return wear(*a); }};
}

Command add_real_wear_command(CLI::App& app) {
  auto a = std::make_shared<RealWearArguments>();
  auto* command = app.add_subcommand("real-wear", "real height loss per segment between two measured plate profiles "
                                                  "(the earlier one cut in equal segments, projected along its normals)");
  command->add_option("earlier", a->earlier_profile, "earlier plate profile (angle_deg,radius_m)")->required()->check(CLI::ExistingFile);
  command->add_option("later", a->later_profile, "later plate profile")->required()->check(CLI::ExistingFile);
  command->add_option("--hours", a->hours, "operating hours between them")->required()->check(CLI::PositiveNumber);
  command->add_option("--plates", a->plates, "plates per ring (default 36)")->check(CLI::PositiveNumber);
  command->add_option("--segments", a->segments, "equal segments per plate, as the 1D mesh (default 35)")->check(CLI::PositiveNumber);
  command->add_option("-o,--output", a->output_file, "CSV to write")->required();
  return {command, [a] { return real_wear_between(*a); }};
}

}  // namespace millsim::cli
