#pragma once
// A transfer function baked into a table for one sampling step, so the inner
// loop does one lookup per sample: colour, the opacity of one step, and that
// step's optical depth -ln(1 - alpha) for samples standing for other lengths.
#include <array>
#include <cstdint>
#include <vector>

#include "volume/transfer_function.h"

namespace deflect {

class TransferTable {
 public:
  static constexpr int kSize = 4096;
  struct Entry {
    float r = 0, g = 0, b = 0;
    float alpha = 0;  // opacity of one step
  };

  TransferTable() = default;
  // `step` in voxel lengths: alpha_step = 1 - (1 - alpha)^step.
  TransferTable(const TransferFunction& tf, double step);

  int index(float value) const {
    float x = (value - lo_) * scale_;
    x = x < 0.0f ? 0.0f : x > kSize - 1 ? static_cast<float>(kSize - 1) : x;
    return static_cast<int>(x + 0.5f);
  }
  const Entry& entry(int i) const { return entries_[static_cast<std::size_t>(i)]; }
  float optical_depth(int i) const { return depth_[static_cast<std::size_t>(i)]; }
  // Whether any value in [lo, hi] has non-zero opacity (an O(1) prefix-count query).
  bool any_opacity(float lo, float hi) const {
    const int a = index(lo), b = index(hi);
    return opaque_before_[static_cast<std::size_t>(b) + 1] != opaque_before_[static_cast<std::size_t>(a)];
  }

 private:
  float lo_ = 0, scale_ = 1;
  std::vector<Entry> entries_ = std::vector<Entry>(kSize);
  std::vector<float> depth_ = std::vector<float>(kSize);
  std::vector<std::uint32_t> opaque_before_ = std::vector<std::uint32_t>(kSize + 1);
};

}  // namespace deflect
