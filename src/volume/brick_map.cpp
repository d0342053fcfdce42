#include "volume/brick_map.h"

#include <algorithm>
#include <limits>

#include <tbb/parallel_for.h>

namespace deflect {

BrickMap::BrickMap(const VolumeGrid& grid) {
  const GridSize& n = grid.size();
  // Cells are [i, i + 1] for i in 0 .. n - 2.
  for (int a = 0; a < 3; ++a) bricks_[a] = static_cast<int>((n[a] - 2) / kBrick + 1);
  // Brick c ends at (c + 1) kBrick; the far face is at n - 1.
  for (int a = 0; a < 3; ++a) interior_hi_[a] = static_cast<int>((n[a] - 2) / kBrick) - 1;
  const std::size_t total = static_cast<std::size_t>(bricks_[0]) * bricks_[1] * bricks_[2];
  min_.assign(total, std::numeric_limits<float>::infinity());
  max_.assign(total, -std::numeric_limits<float>::infinity());
  tbb::parallel_for(0, bricks_[2], [&](int bk) {
    for (int bj = 0; bj < bricks_[1]; ++bj)
      for (int bi = 0; bi < bricks_[0]; ++bi) {
        const std::size_t b = static_cast<std::size_t>(bi) + static_cast<std::size_t>(bricks_[0]) *
                                                                   (static_cast<std::size_t>(bj) +
                                                                    static_cast<std::size_t>(bricks_[1]) * bk);
        float lo = min_[b], hi = max_[b];
        const std::int64_t k1 = std::min<std::int64_t>(n[2] - 1, (bk + 1) * kBrick);
        const std::int64_t j1 = std::min<std::int64_t>(n[1] - 1, (bj + 1) * kBrick);
        const std::int64_t i1 = std::min<std::int64_t>(n[0] - 1, (bi + 1) * kBrick);
        for (std::int64_t k = std::int64_t{bk} * kBrick; k <= k1; ++k)
          for (std::int64_t j = std::int64_t{bj} * kBrick; j <= j1; ++j)
            for (std::int64_t i = std::int64_t{bi} * kBrick; i <= i1; ++i) {
              const float v = grid.at(i, j, k);
              lo = std::min(lo, v);
              hi = std::max(hi, v);
            }
        min_[b] = lo;
        max_[b] = hi;
      }
  });
}

}  // namespace deflect
