#pragma once
// Text that goes into result files, the history and the JUnit file: checked for UTF-8.
#include <cstddef>
#include <string_view>

namespace inswb::app {

/// The offset of the first byte of `text` that does not start a valid UTF-8 sequence (overlong
/// forms, surrogates and code points above U+10FFFF are invalid too), or npos when it is all valid.
std::size_t invalid_utf8_at(std::string_view text);

}  // namespace inswb::app
