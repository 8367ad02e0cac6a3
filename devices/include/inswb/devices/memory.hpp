#pragma once
// Large arrays on a VM: first-touch page faults cost about 10 µs per 4 KiB page, a second for a
// 24 h channel (415 MB). Asking for 2 MiB pages turns 100 000 faults into 200.
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace inswb {

/// Reserves room for `n` elements and advises transparent huge pages for it (advice only: where
/// the kernel has none, nothing changes). A vector that already has the room is left alone.
template <class T>
void reserve_with_huge_pages(std::vector<T>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto first = (reinterpret_cast<std::uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
  const auto last = reinterpret_cast<std::uintptr_t>(v.data() + n) & ~(kHuge - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

/// madvise on the whole pages under [data, data + bytes) of a read-only file mapping: `needed`
/// populates them from the page cache in one call (cheaper than a fault every 16 pages), else
/// they leave this process (the page cache keeps them; a later read brings them back unchanged).
/// Advice only: on memory that is not such a mapping it fails and nothing changes.
inline void advise_mapped_pages(const void* data, std::size_t bytes, bool needed) {
  if (bytes == 0) return;
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto first = reinterpret_cast<std::uintptr_t>(data) & ~(page - 1);
  const auto last = (reinterpret_cast<std::uintptr_t>(data) + bytes + page - 1) & ~(page - 1);
#ifdef MADV_POPULATE_READ
  const int populate = MADV_POPULATE_READ;
#else
  const int populate = MADV_WILLNEED;
#endif
  ::madvise(reinterpret_cast<void*>(first), last - first, needed ? populate : MADV_DONTNEED);
}

/// pread(2) of exactly `n` bytes at `at` (retrying short reads and EINTR); false when the file
/// ends first or the read fails.
inline bool pread_fully(int fd, void* into, std::size_t n, off_t at) {
  auto* to = static_cast<char*>(into);
  while (n > 0) {
    const ssize_t got = ::pread(fd, to, n, at);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    to += got;
    at += got;
    n -= static_cast<std::size_t>(got);
  }
  return true;
}

}  // namespace inswb
