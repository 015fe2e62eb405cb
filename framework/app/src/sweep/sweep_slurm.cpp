// A sweep on Slurm: a prerequisite job (the continued base, when it has not run), a job array of
// the unfinished variants, and a report job after the array; written to OUT/slurm/ and chained by
// OUT/slurm/submit.sh.
#include <millsim/app/sweep/shell.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/error.hpp>

#include "sweep_internal.hpp"

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;
using namespace sweep_detail;

namespace {

/// `millsim run SWEEP -o OUT` with the sweep's --set and --plugin-path options, as shell words.
std::string millsim_command(const Sweep& sweep, const SweepOptions& options, const fs::path& out) {
  std::string command = shell_quote(fs::absolute(options.executable).string()) + " run " + shell_quote(sweep.file.string()) +
                        " -o " + shell_quote(fs::absolute(out).string());
  for (const std::string& o : options.sweep_overrides) command += " --set " + shell_quote(o);
  for (const fs::path& folder : options.plugin_folders) command += " --plugin-path " + shell_quote(fs::absolute(folder).string());
  return command;
}

void write_script(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out.close();
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

/// The #SBATCH lines (sbatch reads them up to the first command), then `set -euo pipefail`.
std::string header(const std::string& job, const Sweep& sweep, const SlurmOptions& slurm, const fs::path& logs, int cpus,
                   const std::string& array = "") {
  std::ostringstream h;
  h << "#!/bin/bash\n# written by `millsim run " << sweep.file.string() << " --slurm`; submitted by submit.sh\n"
    << "#SBATCH --job-name=millsim-" << sweep.name << "-" << job << "\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n"
    << "#SBATCH --chdir=" << fs::current_path().string() << "\n"
    << "#SBATCH --output=" << (logs / (job == "array" ? "%x_%A_%a.out" : "%x_%j.out")).string() << "\n";
  // the site's options (partition, account, time, memory) last, so they win over the defaults
  if (job == "array") h << "#SBATCH --array=" << array << "\n";
  for (const std::string& o : sweep.sbatch_options) h << "#SBATCH " << o << "\n";
  for (const std::string& o : slurm.sbatch_options) h << "#SBATCH " << o << "\n";
  return h.str() + "set -euo pipefail\n";
}

std::string run_command(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe.get()) != nullptr) output += buffer;
  const int status = pclose(pipe.release());
  if (status != 0) throw std::runtime_error(command + " failed:\n" + output);
  return output;
}

}  // namespace

std::vector<std::string> submit_sweep_to_slurm(const Sweep& sweep, PluginRegistry& registry, const SweepOptions& options,
                                               const SlurmOptions& slurm) {
  std::vector<std::string> notes;
  validate_variants(sweep, registry, &notes);
  const fs::path out = fs::absolute(sweep_output_dir(sweep, options)), dir = out / "slurm", logs = dir / "logs";
  for (const fs::path& p : {out, fs::current_path(), fs::absolute(options.executable), sweep.file})
    if (p.string().find_first_of(" \t\n'\"") != std::string::npos)
      throw InputError(p.string() + ": the Slurm scripts' #SBATCH lines cannot hold a path with spaces or quotes: use "
                       "another folder (-o) or submit from one without");
  fs::create_directories(logs);
  fs::create_directories(out / "logs");
  const fs::path state = finished_state(sweep, registry);
  write_sweep_info(sweep, out, state);
  const std::string millsim = millsim_command(sweep, options, out);
  const bool prerequisite = sweep.continuation && state.empty();
  if (prerequisite)
    write_script(dir / "prerequisite.sbatch", header("prerequisite", sweep, slurm, logs, options.threads * std::max(1, options.jobs)) +
                                                 millsim + " --prerequisites-only --threads \"${SLURM_CPUS_PER_TASK:-1}\"\n");
  // Without the base's state no fingerprint can be computed: every variant goes in the array, and
  // each task skips what finished before.
  std::vector<std::string> names;
  for (const SweepVariant& v : sweep.variants)
    if (prerequisite || !variant_finished(sweep, out, v, state, registry)) names.push_back(v.name);
  std::ostringstream array;
  array << header("array", sweep, slurm, logs, options.threads, "0-" + std::to_string(names.empty() ? 0 : names.size() - 1))
        << "variants=(";
  for (const std::string& n : names) array << " " << shell_quote(n);
  array << " )\nvariant=\"${variants[$SLURM_ARRAY_TASK_ID]}\"\nexec " << millsim
        << " --variant=\"$variant\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" > " << shell_quote((out / "logs").string())
        << "/\"$variant\".log 2>&1\n";
  write_script(dir / "array.sbatch", array.str());
  write_script(dir / "report.sbatch", header("report", sweep, slurm, logs, 1) + shell_quote(fs::absolute(options.executable).string()) +
                                          " report " + shell_quote(out.string()) + "\n");
  std::ostringstream submit;
  submit << "#!/bin/bash\n# Submits the sweep " << sweep.name << ": " << (prerequisite ? "the continued base, then " : "")
         << "the job array of " << names.size() << " variant(s), then the report (after the array, whatever its tasks' ends).\n"
         << "set -euo pipefail\ncd " << shell_quote(dir.string()) << "\n";
  if (prerequisite) submit << "base=$(sbatch --parsable prerequisite.sbatch)\necho \"prerequisite job $base\"\n";
  if (!names.empty())
    submit << "array=$(sbatch --parsable " << (prerequisite ? "--dependency=afterok:$base --kill-on-invalid-dep=yes " : "")
           << "array.sbatch)\n"
           << "echo \"variant array job $array\"\nreport=$(sbatch --parsable --dependency=afterany:$array report.sbatch)\n";
  else
    submit << "report=$(sbatch --parsable report.sbatch)\n";
  submit << "echo \"report job $report\"\n";
  write_script(dir / "submit.sh", submit.str());
  std::vector<std::string> lines = notes;
  lines.push_back("wrote " + (dir / "submit.sh").string() + " (" + std::to_string(names.size()) + " of " +
                  std::to_string(sweep.variants.size()) + " variants in the array" + (prerequisite ? ", after the continued base" : "") +
                  "), prerequisite/array/report .sbatch beside it");
  if (slurm.emit_only) {
    lines.push_back("not submitted (--emit-only): bash " + (dir / "submit.sh").string());
    return lines;
  }
  std::istringstream submitted(run_command("bash " + shell_quote((dir / "submit.sh").string())));
  for (std::string line; std::getline(submitted, line);) lines.push_back("submitted: " + line);
  lines.push_back("the report job writes " + (out / "report.md").string() + "; or later: millsim report " + out.string());
  return lines;
}

}  // namespace millsim
