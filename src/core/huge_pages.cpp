#include "core/huge_pages.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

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

namespace {

#if defined(__linux__)
#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23
#endif

// Whether anonymous memory advised MADV_HUGEPAGE gets 2 MiB pages: the
// system's transparent huge pages are "always" or "madvise".
bool huge_pages_offered() {
  static const bool offered = [] {
    std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    if (!f) return false;
    char buf[128] = {};
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    const std::string s(buf, n);
    return s.find("[always]") != std::string::npos || s.find("[madvise]") != std::string::npos;
  }();
  return offered;
}

// MADV_POPULATE_WRITE over [first, last) (page-aligned), in 1 MiB steps: the
// kernel holds the process's memory-map lock for the whole of one call, a
// thread that maps or unmaps memory meanwhile waits for it, and a bind thread
// runs at idle priority, so it may wait for a core while holding it.
void populate_small_pages(std::uintptr_t first, std::uintptr_t last) {
  constexpr std::uintptr_t kStep = std::uintptr_t(1) << 20;
  for (std::uintptr_t p = first; p < last; p += kStep)
    madvise(reinterpret_cast<void*>(p), std::min(kStep, last - p), MADV_POPULATE_WRITE);
}
#endif

}  // namespace

void populate_pages(void* data, std::size_t bytes) {
  advise_huge_pages(data, bytes);
#if defined(__linux__)
  if (!data || bytes < (std::size_t(64) << 10)) return;
  constexpr std::uintptr_t kPage = 4096, kHuge = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = begin & ~(kPage - 1);
  const std::uintptr_t last = (begin + bytes + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t huge_first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t huge_last = (begin + bytes) & ~(kHuge - 1);
  if (!huge_pages_offered() || huge_first >= huge_last) {
    populate_small_pages(first, last);
    return;
  }
  populate_small_pages(first, huge_first);
  populate_small_pages(huge_last, last);
  // One write fault per 2 MiB page, an atomic add of zero that keeps the
  // contents: a fault takes only its own region's lock, not the process's
  // memory-map lock that MADV_POPULATE_WRITE holds.
  for (std::uintptr_t p = huge_first; p < huge_last; p += kHuge)
    __atomic_fetch_add(reinterpret_cast<unsigned char*>(p), static_cast<unsigned char>(0), __ATOMIC_RELAXED);
  // A 2 MiB block that had small pages before (reused heap memory) got one
  // more small page from that fault, not a huge one: map the rest of it.
  const std::size_t pages = (huge_last - huge_first) / kPage, per_block = kHuge / kPage;
  std::vector<unsigned char> resident(pages);
  if (mincore(reinterpret_cast<void*>(huge_first), huge_last - huge_first, resident.data()) != 0) {
    populate_small_pages(huge_first, huge_last);
    return;
  }
  for (std::size_t b = 0; b < pages; b += per_block)
    for (std::size_t q = b; q < b + per_block; ++q)
      if (!(resident[q] & 1)) {
        populate_small_pages(huge_first + b * kPage, huge_first + (b + per_block) * kPage);
        break;
      }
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
