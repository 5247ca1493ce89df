#pragma once
// Asks the kernel to back a large, freshly allocated and not yet touched buffer with
// transparent huge pages (Linux madvise(MADV_HUGEPAGE); a no-op elsewhere or when refused).
// First touch of a 177 MB matrix costs 43,000 page faults with 4 KB pages, which on this
// virtual machine took 0.2-0.4 s of a 1.8 s FastICA fit; with 2 MB pages it takes 90.
// Only the whole 2 MB pages inside [data, data + bytes) are advised; numbers do not change.
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace rcnav::kernels::detail {

inline void advise_huge_pages(void* data, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 4 * kHuge) return;  // small buffers: not worth a system call
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace rcnav::kernels::detail
