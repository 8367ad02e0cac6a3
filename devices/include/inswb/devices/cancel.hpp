#pragma once
// Cancellation (Ctrl-C, SIGTERM). A signal handler may only set a flag, so this is the one piece
// of process-wide state: the CLI's handler raises it, long loops and every AtomicFile commit look
// at it, and a cancelled command unwinds with Cancelled, removing its temporary files.
#include <stdexcept>

namespace inswb {

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

/// Async-signal-safe.
void request_cancel() noexcept;
void clear_cancel() noexcept;
bool cancel_requested() noexcept;
/// Throws Cancelled once request_cancel() was called.
void throw_if_cancelled();

}  // namespace inswb
