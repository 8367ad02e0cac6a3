#include "interrupt.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>

namespace inswb::app::detail {
namespace {
void (*g_previous_int)(int) = SIG_DFL;
void (*g_previous_term)(int) = SIG_DFL;
void on_signal(int) { request_cancel(); }
double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

InterruptGuard::InterruptGuard() {
  clear_cancel();
  g_previous_int = std::signal(SIGINT, on_signal);
  g_previous_term = std::signal(SIGTERM, on_signal);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, g_previous_int);
  std::signal(SIGTERM, g_previous_term);
}

ProgressLine::ProgressLine(const char* what, bool force)
    : what_(what), enabled_(force || ::isatty(2)), start_s_(now_s()) {}

void ProgressLine::update(double fraction, const std::string& detail) {
  throw_if_cancelled();
  if (!enabled_) return;
  const double t = now_s();
  if (last_s_ >= 0.0 && t - last_s_ < 1.0) return;
  last_s_ = t;
  const double elapsed = t - start_s_;
  const double eta = fraction > 0.01 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  std::fprintf(stderr, "\r%s: %5.1f %% %s, elapsed %.0f s, ETA %s   ", what_, 100.0 * fraction, detail.c_str(), elapsed,
               eta >= 0.0 ? (std::to_string(static_cast<long>(eta + 0.5)) + " s").c_str() : "?");
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (enabled_ && last_s_ >= 0.0) std::fprintf(stderr, "\r%s: done in %.1f s%40s\n", what_, now_s() - start_s_, "");
}

}  // namespace inswb::app::detail
