#pragma once
// The Blinn-Phong highlight's power c^shininess, tabulated: std::pow on every
// shaded sample was the single largest cost of a shaded volume frame.
#include <algorithm>
#include <array>
#include <cmath>

namespace deflect {

// c^shininess for c in [0, 1], tabulated and interpolated linearly.
class SpecularTable {
 public:
  explicit SpecularTable(double shininess = 24.0) {
    for (int i = 0; i <= kSize; ++i)
      table_[static_cast<std::size_t>(i)] = static_cast<float>(std::pow(static_cast<double>(i) / kSize, shininess));
    table_[kSize + 1] = table_[kSize];  // so c = 1 needs no special case
  }
  float operator()(float c) const {
    const float x = std::min(1.0f, std::max(0.0f, c)) * kSize;
    const int i = static_cast<int>(x);
    const float* t = table_.data() + i;
    return t[0] + (x - static_cast<float>(i)) * (t[1] - t[0]);
  }

 private:
  static constexpr int kSize = 1024;
  std::array<float, kSize + 2> table_{};
};

}  // namespace deflect
