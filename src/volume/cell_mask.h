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
  // The tables below as plain pointers, taken once per ray: the march
  // stores every sample into its batch, and through those stores the
  // compiler cannot tell that the tables' vectors did not move, so it
  // reloads them from the mask for every test.
  struct View {
    const std::uint64_t* words;
    const std::size_t *word_x, *word_y, *word_z;
    const std::uint8_t *bit_x, *bit_y;
    // Whether the cell holding index-space point (x, y, z) of the extent can
    // show: three conversions, five small-table loads and one bit.
    bool visible(float x, float y, float z) const {
      const auto i = static_cast<std::size_t>(static_cast<std::int64_t>(x));
      const auto j = static_cast<std::size_t>(static_cast<std::int64_t>(y));
      const auto k = static_cast<std::size_t>(static_cast<std::int64_t>(z));
      const std::uint64_t word = words[word_x[i] + word_y[j] + word_z[k]];
      return (word >> (bit_x[i] + bit_y[j]) & 1) != 0;
    }
  };
  View view() const {
    return {words_.data(), word_x_.data(), word_y_.data(), word_z_.data(), bit_x_.data(), bit_y_.data()};
  }
  bool visible(float x, float y, float z) const { return view().visible(x, y, z); }

 private:
  static constexpr std::size_t kWords = 8;  // 512 bits: 8 rows of 8 x 8 cells
  std::vector<std::uint64_t> words_;
  // Per axis, for each voxel index (the last one standing for the last
  // cell): its brick's word offset (z: plus the row), its bit in the word.
  std::vector<std::size_t> word_x_, word_y_, word_z_;
  std::vector<std::uint8_t> bit_x_, bit_y_;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
