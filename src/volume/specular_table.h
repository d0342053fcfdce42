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
    for (int i = 0; i <= kSize; ++i) table_[static_cast<std::size_t>(i)] = std::pow(static_cast<double>(i) / kSize, shininess);
  }
  double operator()(double c) const {
    const double x = std::min(1.0, std::max(0.0, c)) * kSize;
    const int i = std::min(static_cast<int>(x), kSize - 1);
    return table_[i] + (x - i) * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kSize = 1024;
  std::array<double, kSize + 1> table_{};
};

}  // namespace deflect
