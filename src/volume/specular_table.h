#pragma once
// The Blinn-Phong highlight's power c^shininess, tabulated: std::pow on every
// shaded sample was the single largest cost of a shaded volume frame.
#include <algorithm>
#include <array>
#include <cmath>

#include "volume/float4.h"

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
  // Four at once, lane for lane the scalar lookup above.
  Float4 operator()(Float4 c) const {
    Float4 x = select4(0.0f < c, c, Float4{});
    x = select4(x < 1.0f, x, Float4{} + 1.0f) * static_cast<float>(kSize);
    const Int4 i = __builtin_convertvector(x, Int4);
    const float* t = table_.data();
    const Float4 t0{t[i[0]], t[i[1]], t[i[2]], t[i[3]]}, t1{t[i[0] + 1], t[i[1] + 1], t[i[2] + 1], t[i[3] + 1]};
    return t0 + (x - __builtin_convertvector(i, Float4)) * (t1 - t0);
  }

 private:
  static constexpr int kSize = 1024;
  std::array<float, kSize + 2> table_{};
};

}  // namespace deflect
