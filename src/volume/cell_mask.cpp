#include "volume/cell_mask.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace deflect {

CellMask::CellMask(const VolumeGrid& grid, const BrickMap& bricks, const TransferTable& table) {
  const GridSize& n = grid.size();
  const auto& count = bricks.bricks();
  for (int a = 0; a < 3; ++a) last_cell_[a] = static_cast<int>(n[a] - 2);
  // Brick (bi, bj, bk) starts at word ((bk * count_y + bj) * count_x + bi) * kWords.
  const std::size_t stride[3] = {kWords, kWords * static_cast<std::size_t>(count[0]),
                                 kWords * static_cast<std::size_t>(count[0]) * static_cast<std::size_t>(count[1])};
  std::vector<std::size_t>* place[3] = {&place_x_, &place_y_, &place_z_};
  for (int a = 0; a < 3; ++a) {
    place[a]->resize(static_cast<std::size_t>(n[a]));
    for (std::int64_t v = 0; v < n[a]; ++v) {
      const auto cell = static_cast<std::size_t>(std::max<std::int64_t>(0, std::min<std::int64_t>(v, last_cell_[a])));
      const std::size_t word = (cell >> BrickMap::kShift) * stride[a] + (a == 2 ? (cell & 7) : 0);
      const std::size_t bit = a == 0 ? (cell & 7) : a == 1 ? (cell & 7) << 3 : 0;
      (*place[a])[static_cast<std::size_t>(v)] = word * 64 + bit;
    }
  }
  words_.assign(bricks.count() * kWords, 0);
  // One z-row of bricks per task: tasks write disjoint words.
  tbb::parallel_for(0, count[2], [&](int bk) {
    for (int bj = 0; bj < count[1]; ++bj)
      for (int bi = 0; bi < count[0]; ++bi) {
        std::uint64_t* w = words_.data() + bricks.brick_index({bi, bj, bk}) * kWords;
        for (int lk = 0; lk < 8; ++lk) {
          const std::int64_t k = std::int64_t{bk} * 8 + lk;
          if (k > last_cell_[2]) break;
          for (int lj = 0; lj < 8; ++lj) {
            const std::int64_t j = std::int64_t{bj} * 8 + lj;
            if (j > last_cell_[1]) break;
            for (int li = 0; li < 8; ++li) {
              const std::int64_t i = std::int64_t{bi} * 8 + li;
              if (i > last_cell_[0]) break;
              float lo = grid.at(i, j, k), hi = lo;
              for (int c = 1; c < 8; ++c) {
                const float v = grid.at(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
                lo = std::min(lo, v);
                hi = std::max(hi, v);
              }
              // Widened by a few float steps: the trilinear arithmetic may round
              // a hair past its corners, and the mask must never be the cause
              // of a skipped sample that would have shown.
              const float slack = 4e-6f * std::max(std::abs(lo), std::abs(hi));
              if (table.any_opacity(lo - slack, hi + slack)) w[lk] |= std::uint64_t{1} << (li | (lj << 3));
            }
          }
        }
      }
  });
}

}  // namespace deflect
