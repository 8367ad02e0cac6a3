#include <inswb/devices/error.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/memory.hpp>
#include <inswb/devices/parallel.hpp>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "binary_log.hpp"

namespace inswb {

LogView view_of(const ImuLog& log) {
  LogView v;
  v.t_ns = log.t_ns.data();
  v.size = log.size();
  v.gyro_signal = log.gyro_signal;
  v.accel_signal = log.accel_signal;
  for (int c = 0; c < kChannelCount; ++c) v.channel[c] = log.channel[c].empty() ? nullptr : log.channel[c].data();
  return v;
}

namespace {

constexpr std::size_t kCheckChunk = std::size_t{1} << 17;  // samples: 1 MB of one array, read into L2

// The record number (1-based) of the first k in [b, e) whose time does not increase or lies
// more than kMaxLogSpanNs from t0; 0 when none.
std::size_t first_bad_time(const std::int64_t* t, std::size_t b, std::size_t e, std::int64_t t0) {
  bool bad = false;
  for (std::size_t k = std::max<std::size_t>(b, 1); k < e; ++k) bad |= t[k] <= t[k - 1];
  // Increasing from t0 (when no earlier chunk failed: else that chunk's record comes first), the
  // chunk's last time is its farthest from t0.
  if (!bad && checked_span_ns(t[e - 1], t0)) return 0;
  for (std::size_t k = std::max<std::size_t>(b, 1); k < e; ++k)
    if (t[k] <= t[k - 1] || !checked_span_ns(t[k], t0)) return k + 1;
  return 0;
}

// The record number of the first NaN or infinity in v[b, e); 0 when none. `sum` gets Σ v over the
// piece (eight interleaved partial sums, vectorized with the test).
std::size_t first_non_finite(const double* v, std::size_t b, std::size_t e, double& sum) {
  constexpr std::uint64_t kExponent = 0x7FF0000000000000ull;  // all ones: NaN or infinity
  bool bad = false;
  double part[8] = {};
  std::size_t k = b;
  for (; k + 8 <= e; k += 8) {
    for (std::size_t j = 0; j < 8; ++j) {
      std::uint64_t u;
      std::memcpy(&u, v + k + j, sizeof u);
      bad |= (u & kExponent) == kExponent;
      part[j] += v[k + j];
    }
  }
  double rest = 0.0;
  for (; k < e; ++k) {
    std::uint64_t u;
    std::memcpy(&u, v + k, sizeof u);
    bad |= (u & kExponent) == kExponent;
    rest += v[k];
  }
  sum = (((part[0] + part[1]) + (part[2] + part[3])) + ((part[4] + part[5]) + (part[6] + part[7]))) + rest;
  if (!bad) return 0;
  for (std::size_t k = b; k < e; ++k)
    if (!std::isfinite(v[k])) return k + 1;
  return 0;
}

}  // namespace

MappedBinaryLog::MappedBinaryLog(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InputError(path.string(), 0, 0, "cannot open for reading");
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size < static_cast<off_t>(detail::kBinaryHeaderBytes)) {
    ::close(fd);
    throw InputError(path.string(), 0, 0, "binary log shorter than its 64-byte header (truncated?)");
  }
  bytes_ = static_cast<std::size_t>(size);
  base_ = ::mmap(nullptr, bytes_, PROT_READ, MAP_PRIVATE, fd, 0);
  if (base_ == MAP_FAILED) {
    ::close(fd);
    base_ = nullptr;
    throw InputError(path.string(), 0, 0, "cannot memory-map the file");
  }
  struct Closer {
    int fd;
    bool kept = false;
    ~Closer() {
      if (!kept) ::close(fd);
    }
  } closer{fd};  // open while the checks read the file, then kept for LogView::copy
  detail::BinaryHeader h{};
  std::memcpy(&h, base_, sizeof h);
  auto fail = [&](const std::string& why) {
    ::munmap(base_, bytes_);
    base_ = nullptr;
    throw InputError(path.string(), 0, 0, why);
  };
  if (std::memcmp(h.magic, detail::kBinaryMagic, 8) != 0) fail("not an inswb binary log (bad magic)");
  if (h.version != detail::kBinaryVersion) fail("binary log version " + std::to_string(h.version) + " is not supported");
  if (h.channel_mask == 0 || h.channel_mask > 63 || h.gyro_signal > 2 || h.accel_signal > 2) fail("binary header: bad channel mask or signal code");
  int channels = 0;
  for (int c = 0; c < kChannelCount; ++c) channels += (h.channel_mask >> c) & 1u;
  const std::uint64_t expected = detail::kBinaryHeaderBytes + 8ull * h.sample_count * (1ull + channels);
  if (h.sample_count > (1ull << 36) || expected != bytes_)
    fail("binary log should hold " + std::to_string(expected) + " bytes but has " + std::to_string(bytes_) +
         (bytes_ < expected ? " (truncated)" : ""));
  const char* p = static_cast<const char*>(base_) + detail::kBinaryHeaderBytes;
  view_.size = h.sample_count;
  view_.t_ns = reinterpret_cast<const std::int64_t*>(p);
  p += 8 * h.sample_count;
  for (int c = 0; c < kChannelCount; ++c) {
    if (!((h.channel_mask >> c) & 1u)) continue;
    view_.channel[c] = reinterpret_cast<const double*>(p);
    p += 8 * h.sample_count;
  }
  view_.gyro_signal = static_cast<Signal>(h.gyro_signal);
  view_.accel_signal = static_cast<Signal>(h.accel_signal);
  view_.residency = advise_mapped_pages;
  // The checks of read_imu_log on every core, read from the file in pieces into a buffer that
  // stays in the cache (2.9 GB for 24 h at 600 Hz): the mapping is left untouched, so opening the
  // log leaves none of it resident, and no page of it is mapped only to be dropped (measured on
  // the 24 h log: 0.22 s, against 0.96 s paging the mapping in and out). A piece is checked by a loop
  // without early exit (vectorized); only a piece with a problem is searched for its first record.
  const std::size_t chunks = (view_.size + kCheckChunk - 1) / kCheckChunk;
  std::vector<int> arrays;  // the channels present, in order
  for (int c = 0; c < kChannelCount; ++c)
    if (view_.channel[c]) arrays.push_back(c);
  std::vector<std::size_t> first_bad((1 + arrays.size()) * chunks, 0);  // record number, 0: none
  std::vector<double> piece_sum(first_bad.size(), 0.0);
  const std::int64_t t0 = view_.size ? view_.t_ns[0] : 0;
  const int workers = parallel_workers(first_bad.size(), hardware_threads());
  std::vector<std::vector<std::int64_t>> buffers(static_cast<std::size_t>(workers), std::vector<std::int64_t>(kCheckChunk + 1));
  bool unreadable = false;
  parallel_for(first_bad.size(), workers, [&](std::size_t item, int worker) {
    const std::size_t array = item / chunks, b = (item % chunks) * kCheckChunk, e = std::min(view_.size, b + kCheckChunk);
    const std::size_t from = array == 0 && b > 0 ? b - 1 : b;  // a time piece starts with the stamp before it
    const char* start = array == 0 ? reinterpret_cast<const char*>(view_.t_ns + from)
                                   : reinterpret_cast<const char*>(view_.channel[arrays[array - 1]] + from);
    std::int64_t* buf = buffers[static_cast<std::size_t>(worker)].data();
    const std::size_t want = (e - from) * sizeof(std::int64_t);
    if (::pread(closer.fd, buf, want, start - static_cast<const char*>(base_)) != static_cast<ssize_t>(want)) {
      unreadable = true;  // a file that shrank after its size was read
      return;
    }
    if (array == 0) {
      const std::size_t r = first_bad_time(buf, b - from, e - from, t0);
      first_bad[item] = r ? from + r : 0;
    } else {
      const std::size_t r = first_non_finite(reinterpret_cast<const double*>(buf), 0, e - from, piece_sum[item]);
      first_bad[item] = r ? from + r : 0;
    }
  });
  if (unreadable) fail("cannot read the whole file (did it change while being read?)");
  std::size_t bad_time = 0, bad_value = 0;
  int bad_channel = -1;
  for (std::size_t i = 0; i < chunks && !bad_time; ++i) bad_time = first_bad[i];
  for (std::size_t array = 1; array <= arrays.size() && bad_channel < 0; ++array) {
    for (std::size_t i = 0; i < chunks && bad_channel < 0; ++i)
      if (const std::size_t r = first_bad[array * chunks + i]) {
        bad_value = r;
        bad_channel = arrays[array - 1];
      }
  }
  if (bad_time) fail("record " + std::to_string(bad_time) + ": time does not increase, or lies more than 100 years from the first sample (a corrupted time stamp)");
  if (bad_channel >= 0)
    fail("record " + std::to_string(bad_value) + ", channel " + channel_name(static_cast<Channel>(bad_channel)) + ": NaN or infinite");
  closer.kept = true;
  fd_ = fd;
  view_.copy = [fd, base = static_cast<const char*>(base_), name = path.string()](const void* from, std::size_t bytes, void* into) {
    if (!pread_fully(fd, into, bytes, static_cast<off_t>(static_cast<const char*>(from) - base)))
      throw InputError(name, 0, 0, "cannot read the file again (did it change while being read?)");
  };
  // Each channel's sum, its pieces added in file order in long double (a few hundred terms), so
  // the Allan phase needs no pass of its own for the mean.
  for (std::size_t array = 1; array <= arrays.size(); ++array) {
    long double total = 0.0L;
    for (std::size_t i = 0; i < chunks; ++i) total += piece_sum[array * chunks + i];
    const int c = arrays[array - 1];
    view_.channel_sum[c] = KnownSum{view_.channel[c], view_.size, static_cast<double>(total)};
  }
}

MappedBinaryLog::~MappedBinaryLog() {
  if (base_) ::munmap(base_, bytes_);
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace inswb
