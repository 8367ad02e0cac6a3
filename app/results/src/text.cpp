#include <inswb/app/text.hpp>

namespace inswb::app {

std::size_t invalid_utf8_at(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned long cp = 0;
    if (c >= 0xC2 && c <= 0xDF)
      n = 1, cp = c & 0x1Fu;
    else if (c >= 0xE0 && c <= 0xEF)
      n = 2, cp = c & 0x0Fu;
    else if (c >= 0xF0 && c <= 0xF4)
      n = 3, cp = c & 0x07u;
    else
      return i;
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= text.size() || (byte(i + k) & 0xC0u) != 0x80u) return i;
      cp = (cp << 6) | (byte(i + k) & 0x3Fu);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += n + 1;
  }
  return std::string_view::npos;
}

}  // namespace inswb::app
