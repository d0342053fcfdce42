#include "volume/huge_page_allocator.h"

#include <sys/mman.h>

namespace deflect {

bool advise_huge_pages(void* p, std::size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
  return p != nullptr && madvise(p, bytes, MADV_HUGEPAGE) == 0;
#else
  (void)p, (void)bytes;
  return false;
#endif
}

void* allocate_maybe_huge(std::size_t bytes) {
  if (bytes == 0) bytes = 1;  // malloc(0) may return null, which would read as failure
  if (bytes >= kHugePage) {
    // aligned_alloc wants a multiple of the alignment.
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    if (void* p = std::aligned_alloc(kHugePage, rounded)) {
      // Before the first touch: pages faulted in later come huge.
      advise_huge_pages(p, rounded);
      return p;
    }
  }
  if (void* p = std::malloc(bytes)) return p;
  throw std::bad_alloc();
}

}  // namespace deflect
