#pragma once
// An allocator for the detector's large per-frame buffers (the votes of a 640x480 frame are
// 120 MB with the in-plane search): from 4 MB on, the block is aligned to 2 MB and the kernel
// is asked to back it with transparent huge pages (madvise MADV_HUGEPAGE), so touching it for
// the first time costs one page fault per 2 MB instead of one per 4 KB. Measured on these
// machines (Debian 12 default: THP "madvise", so nothing gets huge pages unless it asks): a
// one-frame `lchf detect` with 8 forests took 166,000 page faults, 58 % of them filling the vote
// cache, and the whole process run with huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) was
// 0.4-0.6 s faster of 6 s. Where the kernel has no huge pages to give, or THP is off, madvise
// fails quietly and the block is an ordinary one. Small blocks go to operator new as usual.
// Hand-written because neither the standard library nor TBB's scalable allocator (which asks
// for huge pages only process-wide, by environment variable) offers it per container.
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace lchf {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t(2) << 20;
  static constexpr size_t kThreshold = size_t(4) << 20;  // smaller blocks: as std::allocator

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return static_cast<T*>(::operator new(bytes));
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
    ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failing leaves ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) noexcept {
    if (n * sizeof(T) < kThreshold) ::operator delete(p);
    else std::free(p);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

// A vector whose large buffers get huge pages.
template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace lchf
