// A FILE-compressed bag file (rosbag2_compression's SequentialCompressionWriter: one zstd stream per
// file, RFC 8878) streamed into TMPDIR: bounded in size, in the free space it leaves, and
// interruptible.
#include "rosbag2_copy.hpp"

#include <zstd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <memory>
#include <string>
#include <vector>

namespace inswb::detail::ros2 {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxFileBytes = 64ull << 30;    // a FILE-compressed bag file, decompressed
constexpr std::uint64_t kMinFreeBytes = 1ull << 30;     // left free in TMPDIR by a decompressed copy
constexpr std::uint64_t kCheckEveryBytes = 4ull << 20;  // Ctrl-C and free space, while decompressing

[[noreturn]] void refuse(const fs::path& file, const std::string& why) { throw InputError(file.string(), 0, 0, why); }

// The temporary folder's room: refuses `more_bytes` more that would leave less than kMinFreeBytes.
void check_room(const fs::path& source, const fs::path& dir, std::uint64_t more_bytes) {
  std::error_code ec;
  const fs::space_info room = fs::space(dir, ec);
  if (ec || room.available >= kMinFreeBytes + more_bytes) return;
  refuse(source, "its decompressed copy would leave less than 1 GiB free in the temporary folder " + dir.string() +
                     " (" + std::to_string(room.available >> 20) + " MiB free" +
                     (more_bytes ? ", " + std::to_string(more_bytes >> 20) + " MiB to write" : "") +
                     "): set TMPDIR to a folder with room");
}

// Streams `in` (zstd frames) into `out` window by window, so that a bag file of many GiB takes two
// buffers of memory (decompress() holds its whole output, which suits a message, not a file).
void unzstd_file(const fs::path& in, std::FILE* out, const fs::path& out_path) {
  std::ifstream src(in, std::ios::binary);
  if (!src) refuse(in, "cannot open the file");
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  if (!dctx) refuse(in, "zstd: out of memory");
  std::vector<char> src_buf(ZSTD_DStreamInSize()), dst_buf(ZSTD_DStreamOutSize());
  std::uint64_t total_bytes = 0, read_bytes = 0, checked_bytes = 0;
  std::size_t hint = 1;  // 0 once a frame is whole and flushed
  const auto check = [&](std::uint64_t more_bytes) {
    throw_if_cancelled();
    check_room(in, out_path.parent_path(), more_bytes);
    checked_bytes = total_bytes;
  };
  while (src.read(src_buf.data(), static_cast<std::streamsize>(src_buf.size())) || src.gcount() > 0) {
    ZSTD_inBuffer input{src_buf.data(), static_cast<std::size_t>(src.gcount()), 0};
    if (read_bytes == 0) {  // the size the first frame's header announces (RFC 8878 §3.1.1.1.4), if any
      const unsigned long long announced = ZSTD_getFrameContentSize(input.src, input.size);
      const bool known = announced != ZSTD_CONTENTSIZE_UNKNOWN && announced != ZSTD_CONTENTSIZE_ERROR;
      if (known && announced > kMaxFileBytes)
        refuse(in, "announces " + std::to_string(announced) +
                       " bytes decompressed: more than the 64 GiB a bag file may take");
      check(known ? announced : 0);
    }
    read_bytes += input.size;
    ZSTD_outBuffer output{dst_buf.data(), dst_buf.size(), 0};
    // A full output window may hide more output even when the input is used up (zstd's rule),
    // unless the frame just ended: called again, zstd would wait for another frame.
    do {
      output.pos = 0;
      hint = ZSTD_decompressStream(dctx.get(), &output, &input);
      if (ZSTD_isError(hint))
        refuse(in, "byte " + std::to_string(read_bytes - input.size + input.pos) + ": corrupt zstd data (" +
                       ZSTD_getErrorName(hint) + ")");
      total_bytes += output.pos;
      if (total_bytes > kMaxFileBytes) refuse(in, "decompresses to more than the 64 GiB a bag file may take");
      if (std::fwrite(dst_buf.data(), 1, output.pos, out) != output.pos)
        refuse(in, "cannot write its decompressed copy " + out_path.string() + ": " + std::strerror(errno));
      if (total_bytes - checked_bytes >= kCheckEveryBytes) check(0);
    } while (input.pos < input.size || (output.pos == output.size && hint != 0));
  }
  if (read_bytes == 0) refuse(in, "an empty file, where a zstd-compressed bag file was expected");
  if (hint != 0) refuse(in, "the file ends inside a zstd frame (cut short?)");
}

void remove_copy(const fs::path& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path.string() + suffix, ec);
}

}  // namespace

Rosbag2Copy::Rosbag2Copy(const fs::path& compressed) {
  static std::atomic<unsigned> counter{0};
  std::string plain = compressed.filename().string();
  if (plain.size() > 5 && plain.compare(plain.size() - 5, 5, ".zstd") == 0) plain.resize(plain.size() - 5);
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec);
  if (ec) refuse(compressed, "no folder for a temporary file: " + ec.message());
  // The clock and the counter make the name unlikely to exist; "x" makes an existing one harmless.
  std::FILE* out = nullptr;
  for (int attempt = 0; attempt < 100 && !out; ++attempt) {
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = dir / ("inswb-rosbag2-" + std::to_string(now) + "-" + std::to_string(counter++) + "-" + plain);
    out = std::fopen(path_.c_str(), "wbx");  // C11 "x": created here, never an existing file
  }
  if (!out) refuse(path_, std::string("cannot create a temporary file: ") + std::strerror(errno));
  try {
    unzstd_file(compressed, out, path_);
  } catch (...) {
    std::fclose(out);
    remove_copy(path_);
    throw;
  }
  if (std::fclose(out) != 0) {
    const std::string why = std::strerror(errno);
    remove_copy(path_);
    refuse(compressed, "cannot write its decompressed copy " + path_.string() + ": " + why);
  }
}

Rosbag2Copy::~Rosbag2Copy() { remove_copy(path_); }

}  // namespace inswb::detail::ros2
