// The local pool of a sweep (docs/sweeps.md#running-locally): every unfinished variant as a child
// process `millsim run SWEEP --variant NAME`, `jobs` at a time, with a progress line and an ETA;
// signals stop the children with their checkpoints.
#include <millsim/app/run/progress_duration.hpp>
#include <millsim/app/run/stop_signals.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/error.hpp>

#include "sweep_internal.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <thread>

extern char** environ;

namespace millsim {

namespace fs = std::filesystem;
using namespace sweep_detail;

namespace {

struct Child {
  pid_t pid;
  std::size_t variant;
  std::chrono::steady_clock::time_point start;
};

pid_t spawn_variant(const Sweep& sweep, const SweepVariant& v, const SweepOptions& options, const fs::path& out) {
  std::vector<std::string> args{options.executable.string(), "run", sweep.file.string(), "--variant=" + v.name,
                                "-o", out.string(), "--threads", std::to_string(options.threads)};
  for (const std::string& o : options.sweep_overrides) args.insert(args.end(), {"--set", o});
  for (const fs::path& folder : options.plugin_folders) args.insert(args.end(), {"--plugin-path", folder.string()});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = out / "logs" / (v.name + ".log");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("cannot start " + options.executable.string() + ": " + std::strerror(error));
  return pid;
}

std::string duration_text(double seconds) {
  std::ostringstream out;
  const long s = std::lround(seconds);
  if (s >= 3600) out << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

/// A failed child's code: what it exited with, a failure even where that reads ok.
ExitCode failure_code(int exited_with) {
  const ExitCode code = exit_code_from_int(exited_with);
  return code == ExitCode::ok ? ExitCode::other : code;
}

/// Whether a child's variant.json says ok; a child that ended without a final record (a signal,
/// a crash, an early exit) gets a failed one.
bool child_succeeded(const SweepVariant& v, const fs::path& out, int status, const SweepOptions& options) {
  const fs::path dir = variant_dir(out, v.name);
  const YAML::Node record = fs::exists(dir / "variant.json") ? previous_record(dir) : YAML::Node();
  const std::string recorded = record.IsMap() ? record["status"].as<std::string>("") : "";
  if (recorded == "ok" || recorded == "failed" || recorded == "interrupted")
    return recorded == "ok" && WIFEXITED(status) && exit_code_from_int(WEXITSTATUS(status)) == ExitCode::ok;
  std::ostringstream why;
  if (WIFSIGNALED(status)) why << "the variant's process ended by signal " << WTERMSIG(status);
  else why << "the variant's process exited with code " << WEXITSTATUS(status) << " without a result";
  why << " (log: " << (out / "logs" / (v.name + ".log")).string() << ")";
  const VariantFingerprint fingerprint{record.IsMap() ? record["fingerprint"].as<std::string>("") : "", {}};
  write_variant_record(dir, v, fingerprint, {WIFSIGNALED(status) ? ExitCode::other : failure_code(WEXITSTATUS(status)), why.str()}, NAN,
                       options.threads);
  return false;
}

/// While a pool runs: SIGINT and SIGTERM (Ctrl-C, a scheduler's time limit) are noted and the
/// children stopped; children still running when the pool leaves (a signal, an error) are
/// terminated and reaped, never left to write on.
struct PoolGuard {
  std::vector<Child>& running;
  const StopSignals signals;
  struct sigaction old_child {};
  explicit PoolGuard(std::vector<Child>& r) : running(r) {
    struct sigaction child {};
    child.sa_handler = SIG_DFL;  // an inherited SIG_IGN would let the kernel reap the children before waitpid
    sigemptyset(&child.sa_mask);
    sigaction(SIGCHLD, &child, &old_child);
  }
  ~PoolGuard() {
    for (const Child& c : running) kill(c.pid, SIGTERM);
    for (const Child& c : running) waitpid(c.pid, nullptr, 0);
    sigaction(SIGCHLD, &old_child, nullptr);
  }
};

/// One pool per sweep folder at a time: a second would remove folders the first writes.
struct FolderLock {
  int fd = -1;
  explicit FolderLock(const fs::path& out) {
    const fs::path file = out / ".sweep.lock";
    fd = open(file.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      close(fd);
      throw InputError(out.string() + ": another millsim is running this sweep folder (" + file.string() + " is locked)");
    }
  }
  ~FolderLock() { close(fd); }  // closing releases the lock
};

}  // namespace

double logged_eta_s(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return -1.0;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 4096));  // the last progress lines
  const std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = tail.rfind("ETA ");
  if (at == std::string::npos) return -1.0;
  const double eta = parse_duration(tail.c_str() + at + 4);
  if (eta < 0.0) return -1.0;
  // the line is as old as the log's last write (a line comes every 5 % of a run)
  const double age_s = std::chrono::duration<double>(fs::file_time_type::clock::now() - fs::last_write_time(log)).count();
  return std::max(0.0, eta - std::max(0.0, age_s));
}

double sweep_time_left(const std::vector<double>& running_left, std::size_t waiting, double mean_s, int jobs) {
  double work = mean_s * static_cast<double>(waiting), longest = 0.0;
  for (double left : running_left) {
    work += left;
    longest = std::max(longest, left);
  }
  return std::max(work / std::max(1, jobs), longest);
}

namespace {

/// The pool's state while it runs: what waits, what runs, what ended how.
class Pool {
 public:
  Pool(const Sweep& sweep, const SweepOptions& options, const fs::path& out, std::vector<std::size_t> waiting,
       std::size_t done)
      : sweep_(sweep), options_(options), out_(out), waiting_(std::move(waiting)), done_(done), guard_(running_) {
    std::reverse(waiting_.begin(), waiting_.end());  // pop_back takes them in the file's order
  }

  /// Runs every waiting variant; the sweep's exit code.
  ExitCode run() {
    while (!waiting_.empty() || !running_.empty()) {
      if (StopSignals::noted() != 0)
        throw InterruptedError("sweep " + sweep_.name + " interrupted by signal " + std::to_string(StopSignals::noted()) +
                               " with " + std::to_string(running_.size()) +
                               " variant(s) running (stopped with a checkpoint); a rerun goes on");
      const bool started = start_waiting(), ended = reap_ended();
      if (started || ended || std::chrono::steady_clock::now() - last_line_ > std::chrono::seconds(60)) progress();
      if (!running_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return failed_ > 0 ? ExitCode::numerical : interrupted_ > 0 ? ExitCode::interrupted : ExitCode::ok;
  }

 private:
  /// Starts variants while fewer than `jobs` run; whether one started.
  bool start_waiting() {
    bool started = false;
    while (!waiting_.empty() && static_cast<int>(running_.size()) < std::max(1, options_.jobs)) {
      const std::size_t i = waiting_.back();
      waiting_.pop_back();
      const fs::path dir = variant_dir(out_, sweep_.variants[i].name);
      // its old record is set aside: a child that ends before writing a new one cannot leave an old "ok"
      if (fs::exists(dir / "variant.json")) fs::rename(dir / "variant.json", dir / "variant.previous.json");
      running_.push_back({spawn_variant(sweep_, sweep_.variants[i], options_, out_), i, std::chrono::steady_clock::now()});
      started = true;
    }
    return started;
  }

  /// Reaps the children that ended and counts how; whether one ended.
  bool reap_ended() {
    bool ended_any = false;
    for (auto it = running_.begin(); it != running_.end();) {
      int status = 0;
      const pid_t ended = waitpid(it->pid, &status, WNOHANG);
      if (ended == 0) {
        ++it;
        continue;
      }
      if (ended < 0) status = W_EXITCODE(to_int(ExitCode::other), 0);  // lost (ECHILD): failed without a result
      const SweepVariant& v = sweep_.variants[it->variant];
      walls_.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count());
      const bool ok = child_succeeded(v, out_, status, options_);
      ++done_;
      if (!ok && WIFEXITED(status) && exit_code_from_int(WEXITSTATUS(status)) == ExitCode::interrupted) {  // a signal to the variant alone
        ++interrupted_;
        sink(options_) << "sweep " << sweep_.name << ": variant " << v.name
                       << " interrupted with a checkpoint (a rerun goes on from it)\n";
      } else if (!ok) {
        ++failed_;
        sink(options_) << "sweep " << sweep_.name << ": variant " << v.name << " failed (see "
                       << (variant_dir(out_, v.name) / "variant.json").string() << ")\n";
      }
      it = running_.erase(it);
      ended_any = true;
    }
    return ended_any;
  }

  void progress() {
    std::ostringstream line;
    line << "sweep " << sweep_.name << ": " << done_ << "/" << sweep_.variants.size() << " done, " << failed_ << " failed, "
         << (interrupted_ > 0 ? std::to_string(interrupted_) + " interrupted, " : "") << running_.size() << " running, "
         << waiting_.size() << " waiting";
    if (!walls_.empty() && (running_.size() + waiting_.size()) > 0) {
      double mean = 0.0;
      for (double w : walls_) mean += w / static_cast<double>(walls_.size());
      const auto now = std::chrono::steady_clock::now();
      std::vector<double> running_left;
      for (const Child& c : running_) {  // a variant slower than the mean (a smaller dt) says what it has left
        const double by_mean = mean - std::chrono::duration<double>(now - c.start).count();
        running_left.push_back(std::max({0.0, by_mean, logged_eta_s(out_ / "logs" / (sweep_.variants[c.variant].name + ".log"))}));
      }
      line << "; ETA " << duration_text(sweep_time_left(running_left, waiting_.size(), mean, options_.jobs));
    }
    sink(options_) << line.str() << std::endl;
    last_line_ = std::chrono::steady_clock::now();
  }

  const Sweep& sweep_;
  const SweepOptions& options_;
  const fs::path out_;
  std::vector<std::size_t> waiting_;
  std::vector<Child> running_;
  std::size_t done_ = 0, failed_ = 0, interrupted_ = 0;
  std::vector<double> walls_;
  std::chrono::steady_clock::time_point last_line_ = std::chrono::steady_clock::now();
  const PoolGuard guard_;  // last: destroyed first, while running_ is still there
};

}  // namespace

ExitCode run_sweep(const Sweep& sweep, PluginRegistry& registry, const SweepOptions& options) {
  std::vector<std::string> notes;
  validate_variants(sweep, registry, &notes);
  for (const std::string& note : notes) sink(options) << "sweep " << sweep.name << ": note: " << note << "\n";
  const fs::path out = sweep_output_dir(sweep, options);
  fs::create_directories(out / "logs");
  const FolderLock lock(out);
  const fs::path state = run_sweep_prerequisites(sweep, registry, options);
  std::vector<std::size_t> waiting;
  std::size_t done = 0;
  for (std::size_t i = 0; i < sweep.variants.size(); ++i) {
    std::string why;
    if (variant_finished(sweep, out, sweep.variants[i], state, registry, &why)) {
      ++done;
      continue;
    }
    waiting.push_back(i);
    if (!why.empty()) sink(options) << "sweep " << sweep.name << ": variant " << sweep.variants[i].name << ": running it again: " << why << "\n";
  }
  sink(options) << "sweep " << sweep.name << ": " << sweep.variants.size() << " variants, " << done << " done before, "
                << waiting.size() << " to run, " << options.jobs << " at a time with " << options.threads << " thread"
                << (options.threads == 1 ? "" : "s") << " each; logs in " << (out / "logs").string() << "\n";
  Pool pool(sweep, options, out, std::move(waiting), done);  // its guard holds the signals through the report too
  const ExitCode code = pool.run();
  for (const std::string& line : report_sweep(out)) sink(options) << line << "\n";
  return code;
}

}  // namespace millsim
