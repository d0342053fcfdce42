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
  // Entries are interpolated linearly, and a segment of the function
  // (between two of its points) should span many: at least kPerSegment
  // entries for the shortest, with kMinSize entries over the points' whole
  // span and at most kMaxSize. The spacing of the entries is a power of two
  // and they sit at its multiples, so points at such values (integers, for
  // the maps of integer data) fall on entries, where interpolation follows a
  // piecewise-linear function exactly. A colour map over a 16-bit range with
  // a sharp opacity ramp gets the larger table it needs; maps of a few points
  // over an 8-bit range (the examples') keep a small one.
  static constexpr int kMinSize = 4096;
  static constexpr int kMaxSize = 1 << 18;
  static constexpr double kPerSegment = 256;
  struct Entry {
    float r = 0, g = 0, b = 0;
    float alpha = 0;  // opacity of one step
  };
  // Where a value falls: entry i and the fraction f of the way to entry i + 1
  // (clamped to the table: constant beyond the function's first and last points).
  struct Place {
    int i = 0;
    float f = 0;
  };

  TransferTable() = default;
  // `step` in voxel lengths: alpha_step = 1 - (1 - alpha)^step.
  TransferTable(const TransferFunction& tf, double step);

  int size() const { return static_cast<int>(entries_.size()) - 1; }
  // Whether values blend the two entries around them. Where every segment of
  // the function spans kPerSegment entries or more, the nearest entry is as
  // good and a dvr sample cheaper (blending cost the MRI frame some 5%); a
  // table capped at kMaxSize before that (a ramp one value wide over a
  // 16-bit span) blends.
  bool blends() const { return blends_; }
  Place place(float value) const { return blends_ ? place_as<true>(value) : place_as<false>(value); }
  // The same, for loops made for one way or the other: the nearest entry's
  // place has f = 0, and the *_as<false> lookups read that entry alone.
  template <bool kBlend>
  Place place_as(float value) const {
    float x = (value - lo_) * scale_;
    x = x < 0.0f ? 0.0f : x > last_ ? last_ : x;
    if constexpr (!kBlend) return {static_cast<int>(x + 0.5f), 0.0f};
    const int i = static_cast<int>(x);
    return {i, x - static_cast<float>(i)};
  }
  template <bool kBlend>
  float alpha_as(Place p) const {
    if constexpr (kBlend) return alpha(p);
    return entries_[static_cast<std::size_t>(p.i)].alpha;
  }
  template <bool kBlend>
  Entry entry_as(Place p) const {
    if constexpr (kBlend) return entry(p);
    return entries_[static_cast<std::size_t>(p.i)];
  }
  template <bool kBlend>
  float optical_depth_as(Place p) const {
    if constexpr (kBlend) return optical_depth(p);
    return depth_[static_cast<std::size_t>(p.i)];
  }
  // The opacity of one step at a place: the cheap part, for the test whether a sample shows.
  float alpha(Place p) const {
    const Entry* e = entries_.data() + p.i;  // e[1] exists: a copy of the last entry follows it
    return e[0].alpha + p.f * (e[1].alpha - e[0].alpha);
  }
  Entry entry(Place p) const {
    const Entry* e = entries_.data() + p.i;
    const auto mix = [&](float a, float b) { return a + p.f * (b - a); };
    return {mix(e[0].r, e[1].r), mix(e[0].g, e[1].g), mix(e[0].b, e[1].b), mix(e[0].alpha, e[1].alpha)};
  }
  // The optical depth -ln(1 - alpha) of one step, interpolated the same way.
  float optical_depth(Place p) const {
    const float* d = depth_.data() + p.i;
    return d[0] + p.f * (d[1] - d[0]);
  }
  // Whether any value in [lo, hi] has non-zero opacity (an O(1) prefix-count
  // query over the entries its lookups read: the one above too where they blend).
  bool any_opacity(float lo, float hi) const {
    const int a = place(lo).i, b = place(hi).i + (blends_ ? 1 : 0);
    return opaque_before_[static_cast<std::size_t>(b) + 1] != opaque_before_[static_cast<std::size_t>(a)];
  }

 private:
  float lo_ = 0, scale_ = 1, last_ = kMinSize - 1;  // last_: the last entry's index
  bool blends_ = false;
  // One entry more than size(): a copy of the last, for interpolation at the top.
  std::vector<Entry> entries_ = std::vector<Entry>(kMinSize + 1);
  std::vector<float> depth_ = std::vector<float>(kMinSize + 1);
  std::vector<std::uint32_t> opaque_before_ = std::vector<std::uint32_t>(kMinSize + 2);
};

}  // namespace deflect
