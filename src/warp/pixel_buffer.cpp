#include "warp/pixel_buffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace deflect::warp {

std::string sample_type_name(SampleType type) {
  switch (type) {
    case SampleType::U8: return "8-bit";
    case SampleType::U16: return "16-bit";
    case SampleType::F32: return "float";
    case SampleType::F64: return "double";
  }
  return "?";
}

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}

PixelBuffer::PixelBuffer(const PixelLayout& layout) : layout_(layout) {
  const std::size_t bytes = layout.total_bytes();
  if (bytes == 0) return;
  // Large images sit on 2 MiB pages: a 4096x4096 RGBA picture would otherwise
  // take 16384 page faults on first touch, a measurable part of the warp.
  const bool huge = bytes >= 4 * kHugePage;
  const std::size_t align = huge ? kHugePage : 64;
  const std::size_t rounded = (bytes + align - 1) / align * align;
  void* p = std::aligned_alloc(align, rounded);
  if (!p) throw std::bad_alloc();
  if (huge) (void)::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure only costs speed
  data_.reset(static_cast<std::byte*>(p));
}

void PixelBuffer::Free::operator()(std::byte* p) const { std::free(p); }

}  // namespace deflect::warp
