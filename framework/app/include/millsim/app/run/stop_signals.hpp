#pragma once
// SIGTERM (a scheduler's time limit) and SIGINT (Ctrl-C) noted while an object of StopSignals
// lives, the previous handlers back after it: a run and a sweep's pool stop between their steps.
#include <csignal>

namespace millsim {

class StopSignals {
 public:
  StopSignals() {
    noted_ = 0;
    struct sigaction stop {};
    stop.sa_handler = note;
    stop.sa_flags = SA_RESTART;  // writes to a terminal or a pipe go on after the signal
    sigemptyset(&stop.sa_mask);
    sigaction(SIGTERM, &stop, &old_term_);
    sigaction(SIGINT, &stop, &old_int_);
  }
  ~StopSignals() {
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal noted since construction, 0 if none.
  static int noted() { return noted_; }

 private:
  static void note(int signal) { noted_ = signal; }
  static inline volatile std::sig_atomic_t noted_ = 0;
  struct sigaction old_term_ {}, old_int_ {};
};

}  // namespace millsim
