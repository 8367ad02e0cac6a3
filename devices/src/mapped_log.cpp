#include <inswb/devices/error.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/memory.hpp>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>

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

constexpr std::size_t kCheckChunk = std::size_t{1} << 21;  // samples: 16 MB of one array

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
  ::close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    throw InputError(path.string(), 0, 0, "cannot memory-map the file");
  }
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
  // The checks of read_imu_log, on two threads (2.9 GB for 24 h at 600 Hz), chunk by chunk so
  // that opening the log leaves none of it resident.
  std::size_t bad_time = 0, bad_value = 0;
  int bad_channel = -1;
  std::thread times([&] {
    const std::int64_t t0 = view_.t_ns[0];  // kept: its page is dropped with the first chunk
    for (std::size_t b = 0; b < view_.size && !bad_time; b += kCheckChunk) {
      const std::size_t e = std::min(view_.size, b + kCheckChunk);
      view_.will_read(view_.t_ns + b, (e - b) * sizeof(std::int64_t));
      for (std::size_t k = std::max<std::size_t>(b, 1); k < e; ++k) {
        if (view_.t_ns[k] <= view_.t_ns[k - 1] || !checked_span_ns(view_.t_ns[k], t0)) {
          bad_time = k + 1;
          break;
        }
      }
      view_.done_with(view_.t_ns + b, (e - b) * sizeof(std::int64_t));
    }
  });
  for (int c = 0; c < kChannelCount && bad_channel < 0; ++c) {
    const double* v = view_.channel[c];
    if (!v) continue;
    for (std::size_t b = 0; b < view_.size && bad_channel < 0; b += kCheckChunk) {
      const std::size_t e = std::min(view_.size, b + kCheckChunk);
      view_.will_read(v + b, (e - b) * sizeof(double));
      for (std::size_t k = b; k < e; ++k) {
        if (!std::isfinite(v[k])) {
          bad_value = k + 1;
          bad_channel = c;
          break;
        }
      }
      view_.done_with(v + b, (e - b) * sizeof(double));
    }
  }
  times.join();
  if (bad_time) fail("record " + std::to_string(bad_time) + ": time does not increase, or lies more than 100 years from the first sample (a corrupted time stamp)");
  if (bad_channel >= 0)
    fail("record " + std::to_string(bad_value) + ", channel " + channel_name(static_cast<Channel>(bad_channel)) + ": NaN or infinite");
}

MappedBinaryLog::~MappedBinaryLog() {
  if (base_) ::munmap(base_, bytes_);
}

}  // namespace inswb
