#include <millsim/app/run.hpp>
#include <millsim/app/state_file.hpp>
#include <millsim/app/wear_output.hpp>
#include <millsim/version.hpp>

#include "json.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

std::string format_duration(double seconds) {
  std::ostringstream out;
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  if (s >= 3600) out << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else if (s >= 60) out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  else out << s << "s";
  return out.str();
}

}  // namespace

void write_summary_json(const fs::path& file, const RunSummary& s) {
  std::ofstream out(file);
  out << "{\n"
      << "  \"millsim_version\": " << json_string(MILLSIM_VERSION) << ",\n"
      << "  \"scenario\": " << json_string(s.scenario) << ",\n"
      << "  \"status\": " << json_string(s.status) << ",\n"
      << "  \"exit_code\": " << s.exit_code << ",\n"
      << "  \"message\": " << json_string(s.message) << ",\n"
      << "  \"balls\": " << s.balls << ",\n"
      << "  \"facets\": " << s.facets << ",\n"
      << "  \"planes\": " << s.planes << ",\n"
      << "  \"steps\": " << s.steps << ",\n"
      << "  \"initial_state\": " << json_string(s.initial_state) << ",\n"
      << "  \"derived\": {";
  for (auto it = s.derived.begin(); it != s.derived.end(); ++it)
    out << (it == s.derived.begin() ? "" : ", ") << json_string(it->first) << ": " << json_number(it->second);
  out << "},\n"
      << "  \"start_s\": " << json_number(s.start_s) << ",\n"
      << "  \"dt_s\": " << json_number(s.dt_s) << ",\n"
      << "  \"simulated_s\": " << json_number(s.simulated_s) << ",\n"
      << "  \"wall_s\": " << json_number(s.wall_s) << ",\n"
      << "  \"particle_steps_per_s\": " << json_number(s.particle_steps_per_s) << ",\n"
      << "  \"contacts_final\": " << s.contacts_final << ",\n"
      << "  \"contacts_mean\": " << json_number(s.contacts_mean) << ",\n"
      << "  \"peak_memory_mib\": " << json_number(s.peak_memory_mib) << ",\n"
      << "  \"threads\": " << s.threads << ",\n"
      << "  \"phase_wall_s\": {";
  for (std::size_t p = 0; p < s.phase_wall_s.size(); ++p)
    out << (p ? ", " : "") << json_string(s.phase_wall_s[p].first) << ": " << json_number(s.phase_wall_s[p].second);
  out << "},\n"
      << "  \"timing\": [";
  for (std::size_t i = 0; i < s.timing.size(); ++i)
    out << (i ? ", " : "") << "{\"step\": " << s.timing[i].step << ", \"time_s\": " << json_number(s.timing[i].time_s)
        << ", \"wall_s\": " << json_number(s.timing[i].wall_s) << "}";
  out << "]\n}\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_sphere_state_csv(const fs::path& file, const Scene& scene) {
  std::ofstream out(file);
  out << std::setprecision(17);
  out << "id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,fx_N,fy_N,fz_N,tx_N_m,ty_N_m,tz_N_m,"
         "radius_m,mass_kg\n";
  const Spheres& s = scene.spheres;
  for (const std::uint32_t i : s.indices_by_id()) {
    out << s.id[i];
    for (const Vec3* v : {&s.x[i], &s.v[i], &s.w[i], &s.f[i], &s.torque[i]})
      out << ',' << v->x() << ',' << v->y() << ',' << v->z();
    out << ',' << s.r[i] << ',' << s.m[i] << '\n';
  }
}

RunSummary run_scenario(Scenario& scenario, const PluginRegistry& registry, const RunOptions& options) {
  const fs::path output_dir = options.output_dir.empty() ? scenario.output_dir : options.output_dir;
  fs::create_directories(output_dir);
  {
    std::ofstream resolved(output_dir / "scenario.resolved.yaml");
    resolved << "# resolved by millsim " << MILLSIM_VERSION << " from " << scenario.context.file << "\n";
    for (const auto& [path, text] : scenario.context.overrides) resolved << "# " << text << "\n";
    resolved << scenario.root << "\n";
  }
  if (options.threads > 0) omp_set_num_threads(options.threads);

  RunSummary summary;
  summary.scenario = scenario.name;
  summary.balls = scenario.scene.spheres.size();
  summary.facets = scenario.scene.facet_count();
  summary.planes = scenario.scene.planes.size();
  summary.dt_s = scenario.time.dt;
  summary.start_s = scenario.scene.time;
  summary.derived = scenario.scene.derived;
  if (scenario.initial_state) summary.initial_state = scenario.initial_state->file.string();
  summary.threads = omp_get_max_threads();
  const std::int64_t first_step = scenario.scene.step;
  const std::int64_t steps = scenario.time.steps(scenario.scene.time);
  const std::int64_t timing_every = std::max<std::int64_t>(1, options.timing_every);

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  double last_report = 0.0;
  auto progress = [&](std::int64_t done) {
    if (done % timing_every == 0 || done == steps) summary.timing.push_back({done, scenario.scene.time, elapsed()});
    if (options.log == nullptr) return;
    const bool live = options.progress && done % 64 == 0;
    const bool line_due = options.progress_lines && (done * 20) / steps != ((done - 1) * 20) / steps;
    if (!live && !line_due) return;
    const double wall = elapsed();
    if (live && wall - last_report < 0.25 && done < steps) return;  // a terminal needs a few updates per second
    if (!live && wall - last_report < 10.0) return;                 // a log file of a short run stays short
    last_report = wall;
    const double rate = done / std::max(wall, 1e-9);
    std::ostringstream line;
    line << (live ? "\r" : "") << "  t = " << std::fixed << std::setprecision(4) << scenario.scene.time << " / "
         << scenario.time.end << " s  " << std::setprecision(0) << rate << " steps/s ("
         << std::setprecision(2) << std::scientific << rate * summary.balls << " particle-steps/s)  ETA "
         << format_duration((steps - done) / rate) << (live ? "      " : "\n");
    *options.log << line.str() << std::flush;
  };
  {
    Simulation simulation(scenario, registry, output_dir);
    if (options.log)
      for (const std::string& key : simulation.ignored_plugin_states())
        *options.log << "note: " << summary.initial_state << " holds the saved state of plugin " << key
                     << ", which this scenario does not have (same block, position and name): ignored\n";
    WearOutput wear(simulation, output_dir);
    auto step_done = [&](std::int64_t done) {
      wear.after_step(simulation);
      progress(done);
    };
    try {
      simulation.run(steps, step_done);
    } catch (const NumericalError& e) {
      summary.status = "numerical_failure";
      summary.message = std::string(e.what()) + " The state at the failure is in failure_state.csv.";
      summary.exit_code = 3;
      write_sphere_state_csv(output_dir / "failure_state.csv", scenario.scene);
    }
    simulation.finish();
    wear.write(simulation);  // also after a failure: what was accumulated up to it
    summary.contacts_final = simulation.contacts().size();
    summary.contacts_mean = simulation.mean_contacts();
    for (std::size_t p = 0; p < Simulation::phase_names().size(); ++p)
      summary.phase_wall_s.emplace_back(Simulation::phase_names()[p], simulation.phase_seconds()[p]);
    if (summary.exit_code == 0 && scenario.write_final_state) write_state_file(output_dir / "final_state.h5", simulation);
  }
  if (options.progress && options.log) *options.log << "\n";
  summary.wall_s = elapsed();
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) summary.peak_memory_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  summary.steps = scenario.scene.step - first_step;
  summary.simulated_s = scenario.scene.time;
  summary.particle_steps_per_s =
      summary.wall_s > 0 ? static_cast<double>(summary.balls) * summary.steps / summary.wall_s : 0.0;
  write_summary_json(output_dir / "summary.json", summary);
  return summary;
}

}  // namespace millsim
