#pragma once
// Transparent huge pages for big buffers that are written once, in parallel,
// by the threads that fill them (weight matrices): one 2 MiB fault instead of
// 512 small ones, which on a virtual machine is most of a cold bind's cost.
#include <cstddef>
#include <memory>
#include <vector>

namespace cd {

// Asks the kernel (madvise MADV_HUGEPAGE) to back the 2 MiB-aligned interior
// of [data, data + bytes) with huge pages. Call before the first write; a
// no-op where the system does not offer them or the buffer is small.
void advise_huge_pages(void* data, std::size_t bytes);

// advise_huge_pages, then maps every page of [data, data + bytes) writable:
// the pages' contents are kept (zero for a fresh mapping), only the faults
// are taken up front, at a fraction of their cost one by one. Each 2 MiB page
// of the aligned interior takes one write fault (a block that already held
// small pages, as reused heap memory may, is then completed like the ends,
// as mincore shows); the small pages of the
// unaligned head and tail are mapped by madvise MADV_POPULATE_WRITE (Linux
// 5.14+; on this virtual machine 0.7 us a 4 KiB page instead of 12 us), in
// short calls, since each holds the process's memory-map lock and the editor's
// frame waits for that lock when it maps memory. Where the system offers no
// transparent huge pages the whole range goes the MADV_POPULATE_WRITE way;
// where that call is not supported the pages fault in as they are written.
void populate_pages(void* data, std::size_t bytes);

// Blocks of at least this many bytes are mapped by huge_alloc as whole,
// aligned 2 MiB pages.
inline constexpr std::size_t kHugeAllocMin = std::size_t(256) << 10;

// bytes of storage aligned to 64 bytes, its pages mapped writable before it
// returns. A block of kHugeAllocMin bytes or more is its own anonymous
// mapping, rounded up to whole 2 MiB pages and 2 MiB-aligned, advised as
// huge (MADV_HUGEPAGE) and then populated: zero-filled, and one fault per
// 2 MiB where the system offers transparent huge pages (on this virtual
// machine 0.2 us per 4 KiB of storage against 1-12 us for small pages, which
// the unaligned head and tail of a malloc'd block always are). A smaller
// block comes from operator new (contents undefined). Throws std::bad_alloc
// when the memory is not there. Free with huge_free(p, bytes), same bytes.
void* huge_alloc(std::size_t bytes);
void huge_free(void* p, std::size_t bytes) noexcept;

// std::allocator over huge_alloc: scratch vectors and per-axis weights of a
// bind that are allocated afresh on every bind.
template <class T>
struct PopulatedAllocator {
  using value_type = T;
  PopulatedAllocator() = default;
  template <class U>
  PopulatedAllocator(const PopulatedAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(huge_alloc(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { huge_free(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const PopulatedAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const PopulatedAllocator<U>&) const { return false; }
};
template <class T>
using PopulatedVector = std::vector<T, PopulatedAllocator<T>>;

}  // namespace cd
