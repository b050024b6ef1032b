#include "core/huge_pages.hpp"

#include <algorithm>
#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace cd {

void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (data && last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

void populate_pages(void* data, std::size_t bytes) {
  advise_huge_pages(data, bytes);
#if defined(__linux__)
#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23
#endif
  constexpr std::uintptr_t kPage = 4096;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = begin & ~(kPage - 1);
  const std::uintptr_t last = (begin + bytes + kPage - 1) & ~(kPage - 1);
  // In 4 MiB steps: the kernel holds the process's memory-map lock for the
  // whole of one call, and a thread that maps or unmaps memory meanwhile (the
  // editor's frame, the renderer) waits for it; a step takes ~0.3 ms.
  constexpr std::uintptr_t kStep = std::uintptr_t(4) << 20;
  if (data && bytes >= (std::size_t(64) << 10))
    for (std::uintptr_t p = first; p < last; p += kStep)
      madvise(reinterpret_cast<void*>(p), std::min(kStep, last - p), MADV_POPULATE_WRITE);
#endif
}

}  // namespace cd
