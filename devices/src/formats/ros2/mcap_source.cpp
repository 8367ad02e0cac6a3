// Being written (issue 26).
#include <inswb/devices/error.hpp>

#include "message_source.hpp"

namespace inswb::detail::ros2 {
std::unique_ptr<MessageSource> open_mcap(const std::filesystem::path& path) {
  throw InputError(path.string(), 0, 0, "MCAP reading is not built yet");
}
}  // namespace inswb::detail::ros2
