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
    const std::size_t *place_x, *place_y, *place_z;
    // Whether the cell holding index-space point (x, y, z) of the extent can
    // show: three conversions, three small-table loads and one bit.
    bool visible(float x, float y, float z) const {
      const std::size_t place = place_x[static_cast<std::size_t>(static_cast<std::int64_t>(x))] +
                                place_y[static_cast<std::size_t>(static_cast<std::int64_t>(y))] +
                                place_z[static_cast<std::size_t>(static_cast<std::int64_t>(z))];
      return (words[place >> 6] >> (place & 63) & 1) != 0;
    }
  };
  View view() const { return {words_.data(), place_x_.data(), place_y_.data(), place_z_.data()}; }
  bool visible(float x, float y, float z) const { return view().visible(x, y, z); }

 private:
  static constexpr std::size_t kWords = 8;  // 512 bits: 8 rows of 8 x 8 cells
  std::vector<std::uint64_t> words_;
  // Per axis, for each voxel index (the last one standing for the last
  // cell): the bit its cells start at, 64 times a word offset (its brick's;
  // z: plus the row) plus a bit within the word (x: i & 7, y: 8 (j & 7)).
  // The three add up to the cell's bit, with no carry between the parts.
  std::vector<std::size_t> place_x_, place_y_, place_z_;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
