#pragma once
// An allocator for the large arrays a volume frame samples at random (the
// shading volume, over 100 MB for an MRI head): a shaded sample reads four
// rows of voxels hundreds of kilobytes apart, so with 4 KiB pages nearly every
// sample misses the TLB. Blocks of 2 MiB or more are aligned to 2 MiB and
// marked MADV_HUGEPAGE, which lets the kernel back them with transparent huge
// pages when it runs them in `madvise` mode. Where the kernel declines (THP
// off, no huge page free) the memory is ordinary pages: nothing else changes.
#include <cstddef>
#include <cstdlib>
#include <new>

namespace deflect {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Asks for huge pages over [p, p + bytes); false where the kernel refuses
// (a range not aligned to a page, THP compiled out). Harmless either way.
bool advise_huge_pages(void* p, std::size_t bytes) noexcept;

// Memory for `bytes`, freed with std::free: 2 MiB-aligned and advised when
// large, plain malloc otherwise or when the aligned request fails.
void* allocate_maybe_huge(std::size_t bytes);

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_maybe_huge(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

}  // namespace deflect
