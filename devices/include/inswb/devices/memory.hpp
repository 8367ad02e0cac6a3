#pragma once
// Large arrays on a VM: first-touch page faults cost about 10 µs per 4 KiB page, a second for a
// 24 h channel (415 MB). Asking for 2 MiB pages turns 100 000 faults into 200.
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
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

/// Gives the whole pages under [data, data + bytes) of private anonymous memory back to the
/// kernel (they read as zeros afterwards): for a buffer whose contents were consumed, so that the
/// next fresh pages can be these, touched a moment ago, rather than pages the VM must back anew
/// (docs/allan.md: 1.9 ms a MB against 0.13 ms on this project's VM). Advice only.
inline void release_pages(const void* data, std::size_t bytes) {
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto first = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const auto last = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

/// Appends `from` to `into` and leaves `from` empty, giving `from`'s memory back to the kernel a
/// huge page at a time as it is copied (pieces end on its 2 MB boundaries, so that whole huge pages
/// go back): the fresh pages `into` grows into are then mostly those, 0.13 ms a MB on this
/// project's VM instead of 1.9 ms for pages it must back anew.
template <class T>
void append_releasing(std::vector<T>& into, std::vector<T>& from) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto base = reinterpret_cast<std::uintptr_t>(from.data());
  for (std::size_t k = 0; k < from.size();) {
    const std::uintptr_t boundary = ((base + k * sizeof(T)) / kHuge + 1) * kHuge;
    const std::size_t end = std::min(from.size(), (boundary - base + sizeof(T) - 1) / sizeof(T));
    into.insert(into.end(), from.begin() + static_cast<std::ptrdiff_t>(k),
                from.begin() + static_cast<std::ptrdiff_t>(end));
    release_pages(from.data() + k, (end - k) * sizeof(T));
    k = end;
  }
  std::vector<T>().swap(from);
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
