#pragma once
// Which cells of a volume can show at all: one bit per cell (the trilinear
// cube between 8 voxel centres), set when the value range of its 8 corners
// holds a non-zero opacity in the transfer table. Trilinear values stay
// within their corners' range and the table index is monotone in the value,
// so a sample in a clear cell has zero opacity: skipping it changes nothing.
// In the MRI head three quarters of the samples in visible bricks are clear
// (the dark gap between skin and brain), and this test costs a few integer
// operations on one cache line per brick instead of a trilinear fetch.
//
// Bits are grouped by the 8^3 bricks of BrickMap: a brick's 512 bits are one
// 64-byte line, so a ray crossing a brick touches one line of the mask.
#include <array>
#include <cstdint>
#include <vector>

#include "volume/brick_map.h"
#include "volume/transfer_table.h"
#include "volume/volume_grid.h"

namespace deflect {

class CellMask {
 public:
  CellMask() = default;
  CellMask(const VolumeGrid& grid, const BrickMap& bricks, const TransferTable& table);

  // Whether any cell of brick b can show.
  bool brick_any(std::size_t b) const {
    const std::uint64_t* w = words_.data() + b * kWords;
    return (w[0] | w[1] | w[2] | w[3] | w[4] | w[5] | w[6] | w[7]) != 0;
  }
  // Whether the cell holding index-space point (x, y, z) of the extent can show.
  bool visible(float x, float y, float z) const {
    const int i = std::min(static_cast<int>(x), last_cell_[0]);
    const int j = std::min(static_cast<int>(y), last_cell_[1]);
    const int k = std::min(static_cast<int>(z), last_cell_[2]);
    const std::size_t b = static_cast<std::size_t>(i >> BrickMap::kShift) +
                          bricks_x_ * (static_cast<std::size_t>(j >> BrickMap::kShift) +
                                       bricks_y_ * static_cast<std::size_t>(k >> BrickMap::kShift));
    const std::uint64_t word = words_[b * kWords + static_cast<std::size_t>(k & 7)];
    return (word >> ((i & 7) | ((j & 7) << 3)) & 1) != 0;
  }

 private:
  static constexpr std::size_t kWords = 8;  // 512 bits: 8 rows of 8 x 8 cells
  std::vector<std::uint64_t> words_;
  std::size_t bricks_x_ = 0, bricks_y_ = 0;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
