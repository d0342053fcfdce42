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
  // Entries are looked up by the nearest one, so a segment of the function
  // (between two of its points) must span many: at least kPerSegment entries
  // for the shortest, with kMinSize entries over the points' whole span and
  // at most kMaxSize. A colour map over a 16-bit range with a sharp opacity
  // ramp gets the larger table it needs; maps of a few points over an 8-bit
  // range (the examples') keep 4096.
  static constexpr int kMinSize = 4096;
  static constexpr int kMaxSize = 1 << 18;
  static constexpr double kPerSegment = 256;
  struct Entry {
    float r = 0, g = 0, b = 0;
    float alpha = 0;  // opacity of one step
  };

  TransferTable() = default;
  // `step` in voxel lengths: alpha_step = 1 - (1 - alpha)^step.
  TransferTable(const TransferFunction& tf, double step);

  int size() const { return static_cast<int>(entries_.size()); }
  int index(float value) const {
    float x = (value - lo_) * scale_;
    x = x < 0.0f ? 0.0f : x > last_ ? last_ : x;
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
  float lo_ = 0, scale_ = 1, last_ = kMinSize - 1;  // last_: the last entry's index
  std::vector<Entry> entries_ = std::vector<Entry>(kMinSize);
  std::vector<float> depth_ = std::vector<float>(kMinSize);
  std::vector<std::uint32_t> opaque_before_ = std::vector<std::uint32_t>(kMinSize + 1);
};

}  // namespace deflect
