#include "core/huge_pages.hpp"

#include <algorithm>
#include <cstdint>
#include <new>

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

namespace {

constexpr std::size_t kHuge = std::size_t(2) << 20;

std::size_t huge_length(std::size_t bytes) { return (bytes + kHuge - 1) & ~(kHuge - 1); }

}  // namespace

void* huge_alloc(std::size_t bytes) {
  if (bytes < kHugeAllocMin) return ::operator new(std::max<std::size_t>(bytes, 1), std::align_val_t(64));
#if defined(__linux__)
  const std::size_t len = huge_length(bytes);
  // A length that is a whole number of 2 MiB pages gets a 2 MiB-aligned
  // address from Linux 6.7 on; elsewhere map 2 MiB more and trim to alignment.
  void* p = mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  if (reinterpret_cast<std::uintptr_t>(p) % kHuge != 0) {
    munmap(p, len);
    void* raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto begin = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (begin + kHuge - 1) & ~(kHuge - 1);
    if (aligned > begin) munmap(raw, aligned - begin);
    const std::uintptr_t tail = begin + len + kHuge - (aligned + len);
    if (tail > 0) munmap(reinterpret_cast<void*>(aligned + len), tail);
    p = reinterpret_cast<void*>(aligned);
  }
  populate_pages(p, len);
  return p;
#else
  return ::operator new(bytes, std::align_val_t(64));
#endif
}

void huge_free(void* p, std::size_t bytes) noexcept {
  if (!p) return;
#if defined(__linux__)
  if (bytes >= kHugeAllocMin) {
    munmap(p, huge_length(bytes));
    return;
  }
#endif
  ::operator delete(p, std::align_val_t(64));
}

}  // namespace cd
