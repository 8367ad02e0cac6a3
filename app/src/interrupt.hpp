#pragma once
// Ctrl-C for long commands: SIGINT only raises a flag (the one piece of process-wide state, as a
// signal handler needs), which the progress callback turns into an exception between steps, so
// that no result file is written and every temporary one is removed by its destructor.
#include <stdexcept>

namespace inswb::app::detail {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Installs the SIGINT handler for its lifetime and restores the previous one.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// Throws Interrupted once Ctrl-C was pressed.
  static void check();
};

/// Progress with an ETA on stderr, at most once a second, only when stderr is a terminal or
/// `force` is set.
class ProgressLine {
 public:
  ProgressLine(const char* what, bool force);
  void update(double fraction, const std::string& detail);
  void finish();

 private:
  const char* what_;
  bool enabled_;
  double start_s_, last_s_ = -1.0;
};

}  // namespace inswb::app::detail
