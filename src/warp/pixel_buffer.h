#pragma once
// An image in memory for warping: interleaved channels of one sample type,
// rows top first, no padding. Storage is left uninitialised: every byte is
// written by the reader or the warp, and zero-filling 64 MB first would cost
// as much as copying it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace deflect::warp {

// 8- and 16-bit files keep their integers (the 8-bit fast path, bit-exact
// copies). Files with a 32-bit integer or a 64-bit float channel are held as
// double, which holds those exactly (float's 24 bits turned 16777217 into
// 16777216); everything else (half, float, other integers) as float. Both
// are converted back to the file's type when written.
enum class SampleType { U8, U16, F32, F64 };

constexpr std::size_t sample_bytes(SampleType type) {
  return type == SampleType::U8 ? 1 : type == SampleType::U16 ? 2 : type == SampleType::F32 ? 4 : 8;
}
std::string sample_type_name(SampleType type);  // "8-bit", "16-bit", "float", "double"

struct PixelLayout {
  int width = 0;
  int height = 0;
  int channels = 0;
  SampleType type = SampleType::U8;

  std::size_t pixel_bytes() const { return sample_bytes(type) * static_cast<std::size_t>(channels); }
  std::size_t row_bytes() const { return pixel_bytes() * static_cast<std::size_t>(width); }
  std::size_t total_bytes() const { return row_bytes() * static_cast<std::size_t>(height); }
  friend bool operator==(const PixelLayout&, const PixelLayout&) = default;
};

class PixelBuffer {
 public:
  PixelBuffer() = default;
  // Throws std::bad_alloc when the memory is not there.
  explicit PixelBuffer(const PixelLayout& layout);

  const PixelLayout& layout() const { return layout_; }
  int width() const { return layout_.width; }
  int height() const { return layout_.height; }
  int channels() const { return layout_.channels; }
  std::size_t row_bytes() const { return layout_.row_bytes(); }

  std::byte* data() { return data_.get(); }
  const std::byte* data() const { return data_.get(); }
  std::byte* row(int y) { return data_.get() + static_cast<std::size_t>(y) * row_bytes(); }
  const std::byte* row(int y) const { return data_.get() + static_cast<std::size_t>(y) * row_bytes(); }
  template <typename T>
  T* pixel(int x, int y) {
    return reinterpret_cast<T*>(row(y)) + static_cast<std::size_t>(x) * static_cast<std::size_t>(channels());
  }
  template <typename T>
  const T* pixel(int x, int y) const {
    return reinterpret_cast<const T*>(row(y)) + static_cast<std::size_t>(x) * static_cast<std::size_t>(channels());
  }

 private:
  struct Free {
    void operator()(std::byte* p) const;
  };
  PixelLayout layout_;
  std::unique_ptr<std::byte[], Free> data_;
};

}  // namespace deflect::warp
