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

// advise_huge_pages, then maps every page of [data, data + bytes) writable in
// one call (madvise MADV_POPULATE_WRITE, Linux 5.14+): the pages' contents
// are kept (zero for a fresh mapping), only the faults are taken up front, at
// a fraction of their cost one by one (on this virtual machine 0.7 us a 4 KiB
// page instead of 12 us, and the unaligned head and tail of the buffer are
// small pages). For big buffers filled right after; where the call is not
// supported the pages fault in as they are written.
void populate_pages(void* data, std::size_t bytes);

// std::allocator whose blocks have their pages populated (populate_pages)
// before the container first writes them: scratch vectors of a bind that are
// allocated afresh on every bind.
template <class T>
struct PopulatedAllocator {
  using value_type = T;
  PopulatedAllocator() = default;
  template <class U>
  PopulatedAllocator(const PopulatedAllocator<U>&) {}
  T* allocate(std::size_t n) {
    T* p = std::allocator<T>().allocate(n);
    populate_pages(p, n * sizeof(T));
    return p;
  }
  void deallocate(T* p, std::size_t n) { std::allocator<T>().deallocate(p, n); }
  template <class U>
  bool operator==(const PopulatedAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const PopulatedAllocator<U>&) const { return false; }
};
template <class T>
using PopulatedVector = std::vector<T, PopulatedAllocator<T>>;

}  // namespace cd
