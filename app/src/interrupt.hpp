#pragma once
// Ctrl-C for every command: SIGINT and SIGTERM only raise the cancellation flag of
// devices/cancel.hpp, which the progress callbacks and every result-file commit turn into
// Cancelled, so that no result file is replaced and every temporary one is removed. The CLI
// boundary maps Cancelled to exit 130.
#include <inswb/devices/cancel.hpp>
#include <string>

namespace inswb::app::detail {

/// Installs the SIGINT/SIGTERM handlers for its lifetime and restores the previous ones.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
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
