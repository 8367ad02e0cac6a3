#pragma once
// Large arrays on a VM: first-touch page faults cost about 10 µs per 4 KiB page, a second for a
// 24 h channel (415 MB). Asking for 2 MiB pages turns 100 000 faults into 200.
#include <sys/mman.h>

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

}  // namespace inswb
