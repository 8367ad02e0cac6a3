#include "decompress.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <inswb/devices/error.hpp>
#include <memory>

namespace inswb::detail::ros2 {
namespace {

// Both libraries are driven the same way: feed the input, let them fill a window of `out`, and
// grow `out` geometrically up to the limit. The output is never allocated from an announced size
// alone, because a lying header would cost its whole size for a few bytes of input.
constexpr std::size_t kFirstWindowBytes = 64 * 1024;

struct Sink {
  std::string& out;
  std::uint64_t limit_bytes;  // the expected size when given, else max_bytes
  std::size_t used_bytes = 0;

  /// Room to write into; empty when the limit is reached.
  std::pair<char*, std::size_t> room() {
    if (used_bytes == out.size()) {
      const std::uint64_t grown =
          std::max<std::uint64_t>(kFirstWindowBytes, 2 * static_cast<std::uint64_t>(out.size()));
      // One byte beyond the limit so that a stream that would go on is seen going on.
      out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(grown, limit_bytes + 1)));
    }
    return {out.data() + used_bytes, out.size() - used_bytes};
  }
};

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& where, const std::string& why) {
  throw InputError(file.string(), 0, 0, where + ": " + why);
}

struct Lz4Free {
  void operator()(LZ4F_dctx* d) const { LZ4F_freeDecompressionContext(d); }
};
struct ZstdFree {
  void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
};

void inflate_lz4(std::string_view in, Sink& sink, const std::filesystem::path& file, const std::string& where) {
  // One context a thread, reset for each input: a 1 h log has thousands of chunks, and creating
  // a context for each was a third of the reading time (perf, 115 MB zstd MCAP).
  thread_local std::unique_ptr<LZ4F_dctx, Lz4Free> dctx;
  if (!dctx) {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) refuse(file, where, "lz4: out of memory");
    dctx.reset(raw);
  }
  LZ4F_resetDecompressionContext(dctx.get());
  std::size_t read_bytes = 0;
  std::size_t hint = 0;  // 0 when the last frame ended: another may start, or the input may end there
  while (read_bytes < in.size()) {
    auto [dst, dst_bytes] = sink.room();
    std::size_t src_bytes = in.size() - read_bytes;
    std::size_t wrote_bytes = dst_bytes;
    hint = LZ4F_decompress(dctx.get(), dst, &wrote_bytes, in.data() + read_bytes, &src_bytes, nullptr);
    if (LZ4F_isError(hint)) refuse(file, where, std::string("corrupt lz4 data (") + LZ4F_getErrorName(hint) + ")");
    read_bytes += src_bytes;
    sink.used_bytes += wrote_bytes;
    if (sink.used_bytes > sink.limit_bytes) return;  // the caller refuses
    if (src_bytes == 0 && wrote_bytes == 0 && dst_bytes > 0) refuse(file, where, "corrupt lz4 data (no progress)");
  }
  // The frame may still hold decoded bytes that did not fit the last window.
  while (hint != 0 && sink.used_bytes <= sink.limit_bytes) {
    auto [dst, dst_bytes] = sink.room();
    std::size_t src_bytes = 0;
    std::size_t wrote_bytes = dst_bytes;
    hint = LZ4F_decompress(dctx.get(), dst, &wrote_bytes, nullptr, &src_bytes, nullptr);
    if (LZ4F_isError(hint)) refuse(file, where, std::string("corrupt lz4 data (") + LZ4F_getErrorName(hint) + ")");
    sink.used_bytes += wrote_bytes;
    if (wrote_bytes == 0) break;
  }
  if (hint != 0 && sink.used_bytes <= sink.limit_bytes) refuse(file, where, "the lz4 data ends inside a frame");
  if (in.empty()) refuse(file, where, "no lz4 frame");
}

void inflate_zstd(std::string_view in, Sink& sink, const std::filesystem::path& file, const std::string& where) {
  thread_local std::unique_ptr<ZSTD_DCtx, ZstdFree> dctx;  // as for lz4: one a thread
  if (!dctx) dctx.reset(ZSTD_createDCtx());
  if (!dctx) refuse(file, where, "zstd: out of memory");
  ZSTD_DCtx_reset(dctx.get(), ZSTD_reset_session_only);
  ZSTD_inBuffer src{in.data(), in.size(), 0};
  std::size_t hint = 1;  // 0 once a frame is whole and flushed
  bool window_full = false;
  // Called again on a full window only while the frame is unfinished: after its end, zstd waits
  // for another frame and would answer a hint, not bytes (an output of exactly 64 KiB failed so).
  while (src.pos < src.size || (window_full && hint != 0)) {
    auto [dst_ptr, dst_bytes] = sink.room();
    ZSTD_outBuffer dst{dst_ptr, dst_bytes, 0};
    hint = ZSTD_decompressStream(dctx.get(), &dst, &src);
    if (ZSTD_isError(hint)) refuse(file, where, std::string("corrupt zstd data (") + ZSTD_getErrorName(hint) + ")");
    sink.used_bytes += dst.pos;
    if (sink.used_bytes > sink.limit_bytes) return;  // the caller refuses
    // A full window may hide more output even when the input is used up (zstd's own rule).
    window_full = dst.pos == dst.size;
  }
  if (in.empty()) refuse(file, where, "no zstd frame");
  if (hint != 0) refuse(file, where, "the zstd data ends inside a frame");
}

std::string bytes_text(std::uint64_t n) { return std::to_string(n) + " bytes"; }

}  // namespace

void decompress(Compression c, std::string_view in, std::optional<std::uint64_t> expected_bytes,
                std::uint64_t max_bytes, std::string& out, const std::filesystem::path& file,
                const std::string& where) {
  if (expected_bytes && *expected_bytes > max_bytes)
    refuse(file, where,
           "announces " + bytes_text(*expected_bytes) + " decompressed, more than the " + bytes_text(max_bytes) +
               " allowed");
  const std::uint64_t limit_bytes = expected_bytes ? *expected_bytes : max_bytes;
  if (c == Compression::kNone) {
    if (in.size() > limit_bytes) {
      refuse(file, where,
             expected_bytes
                 ? "holds " + bytes_text(in.size()) + ", not the " + bytes_text(*expected_bytes) + " announced"
                 : "holds more than the " + bytes_text(max_bytes) + " allowed");
    }
    out.assign(in.data(), in.size());
  } else {
    out.clear();
    Sink sink{out, limit_bytes};
    if (c == Compression::kLz4) {
      inflate_lz4(in, sink, file, where);
    } else {
      inflate_zstd(in, sink, file, where);
    }
    if (sink.used_bytes > limit_bytes) {
      refuse(file, where,
             expected_bytes ? "decompresses to more than the " + bytes_text(*expected_bytes) + " announced"
                            : "decompresses to more than the " + bytes_text(max_bytes) + " allowed");
    }
    out.resize(sink.used_bytes);
  }
  if (expected_bytes && out.size() != *expected_bytes)
    refuse(file, where,
           "decompresses to " + bytes_text(out.size()) + ", not the " + bytes_text(*expected_bytes) + " announced");
}

}  // namespace inswb::detail::ros2
