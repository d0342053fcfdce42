#pragma once
// A uniform grid over balls for point queries ("which fields hold p?"). A point
// looks at one cell, whose list holds the few balls overlapping it, so the cost
// does not grow with the number of deflectors when each point meets only a few;
// the BVH's descent, by contrast, grows with log n and with its nodes' overlap.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace deflect {

template <std::size_t N>
class BallGrid {
 public:
  struct Ball {
    Vec<N> center;
    double radius;
  };

  BallGrid() = default;
  // Builds nothing (usable() is false) when the balls would fill too many cells.
  explicit BallGrid(const std::vector<Ball>& balls, std::size_t max_entries = 1u << 24) {
    if (balls.empty()) return;
    Vec<N> lo = splat<N>(1e300), hi = splat<N>(-1e300);
    std::vector<double> radii;
    for (const Ball& b : balls) {
      lo = min(lo, b.center - splat<N>(b.radius));
      hi = max(hi, b.center + splat<N>(b.radius));
      radii.push_back(b.radius);
    }
    // Cells about as large as a typical ball: each ball then covers a few cells
    // and each cell meets a few balls.
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    double cell = 1.2 * radii[radii.size() / 2];
    // Counted in floating point: balls spread over 1e100 would overflow any
    // integer cell count (a fuzzer found that); a spread no grid can hold
    // leaves the grid unusable and callers use the BVH.
    const double max_cells = 4.0 * static_cast<double>(balls.size()) + 64;
    std::size_t cells = 0;
    for (int attempt = 0; attempt < 64; ++attempt) {
      double total = 1;
      Vec<N> sides;
      for (std::size_t i = 0; i < N; ++i) {
        sides[i] = std::max(1.0, std::ceil((hi[i] - lo[i]) / cell));
        total *= sides[i];
      }
      if (total <= max_cells) {
        for (std::size_t i = 0; i < N; ++i) dims_[i] = static_cast<std::int64_t>(sides[i]);
        cells = static_cast<std::size_t>(total);
        break;
      }
      cell *= 1.5;
    }
    if (cells == 0) return;
    origin_ = lo;
    inv_cell_ = 1.0 / cell;

    std::vector<std::uint32_t> counts(cells + 1, 0);
    std::size_t entries = 0;
    for (const Ball& b : balls) entries += for_each_cell(b, [&](std::size_t c) { ++counts[c + 1]; });
    if (entries > max_entries) return;
    for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
    offsets_ = counts;
    items_.resize(entries);
    for (std::uint32_t k = 0; k < balls.size(); ++k)
      for_each_cell(balls[k], [&](std::size_t c) { items_[counts[c]++] = k; });
  }

  bool usable() const { return !offsets_.empty(); }

  // Calls visit(index) for every ball whose cell list holds p's cell; the caller
  // tests containment. Indices come in ascending order.
  template <typename Visit>
  void for_each_candidate(const Vec<N>& p, Visit&& visit) const {
    std::size_t c = 0;
    for (std::size_t i = N; i-- > 0;) {
      const double x = (p[i] - origin_[i]) * inv_cell_;
      if (!(x >= 0 && x < static_cast<double>(dims_[i]))) return;
      c = c * static_cast<std::size_t>(dims_[i]) + static_cast<std::size_t>(x);
    }
    for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k) visit(items_[k]);
  }

 private:
  // Visits the cells the ball's box overlaps; returns how many.
  template <typename Visit>
  std::size_t for_each_cell(const Ball& b, Visit&& visit) const {
    std::array<std::int64_t, N> first{}, last{};
    std::size_t count = 1;
    for (std::size_t i = 0; i < N; ++i) {
      const auto clamp = [&](double x) {
        return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(x)), 0, dims_[i] - 1);
      };
      first[i] = clamp((b.center[i] - b.radius - origin_[i]) * inv_cell_);
      last[i] = clamp((b.center[i] + b.radius - origin_[i]) * inv_cell_);
      count *= static_cast<std::size_t>(last[i] - first[i] + 1);
    }
    std::array<std::int64_t, N> at = first;
    for (std::size_t n = 0; n < count; ++n) {
      std::size_t c = 0;
      for (std::size_t i = N; i-- > 0;) c = c * static_cast<std::size_t>(dims_[i]) + static_cast<std::size_t>(at[i]);
      visit(c);
      for (std::size_t i = 0; i < N; ++i) {
        if (++at[i] <= last[i]) break;
        at[i] = first[i];
      }
    }
    return count;
  }

  Vec<N> origin_;
  double inv_cell_ = 1.0;
  std::array<std::int64_t, N> dims_{};
  std::vector<std::uint32_t> offsets_, items_;
};

}  // namespace deflect
