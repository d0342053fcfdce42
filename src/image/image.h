#pragma once
// A rendered picture in memory: linear-light RGBA floats, 4 per pixel,
// row-major with the top row first (the order PNG and EXR store rows in).
// Colour is not premultiplied by alpha here: writers store what is given.
#include <cstddef>
#include <vector>

namespace deflect {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;

  static Image blank(int w, int h) {
    Image image{w, h, {}};
    if (w > 0 && h > 0) image.rgba.assign(image.pixel_count() * 4, 0.0f);
    return image;
  }

  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  float* pixel(int x, int y) { return rgba.data() + index(x, y); }
  const float* pixel(int x, int y) const { return rgba.data() + index(x, y); }

 private:
  std::size_t index(int x, int y) const {
    const auto row = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    return (row + static_cast<std::size_t>(x)) * 4;
  }
};

}  // namespace deflect
