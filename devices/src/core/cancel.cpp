#include <csignal>
#include <inswb/devices/cancel.hpp>

namespace inswb {
namespace {
volatile std::sig_atomic_t g_cancel = 0;
}

void request_cancel() noexcept { g_cancel = 1; }
void clear_cancel() noexcept { g_cancel = 0; }
bool cancel_requested() noexcept { return g_cancel != 0; }
void throw_if_cancelled() {
  if (g_cancel) throw Cancelled();
}

}  // namespace inswb
