#pragma once
// Exact coordinates as a hash key. Files (and our own midpoints) repeat a
// position bit for bit wherever they mean the same point, even when they keep
// separate vertices there (for distinct normals along a crease).
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/vec.h"

namespace deflect {

struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;

  static PositionKey of(const Vec3& p) {
    PositionKey k;
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] == 0.0 ? 0.0 : p[i];  // -0 and +0 are one point
      std::memcpy(&k.bits[i], &x, sizeof x);
    }
    return k;
  }
};

// A vector's coordinates exactly, as bits: keys that must tell -0 from +0
// and let a NaN match itself (PositionKey merges the zeros on purpose).
inline std::array<std::uint64_t, 3> bits_of(const Vec3& v) {
  return {std::bit_cast<std::uint64_t>(v[0]), std::bit_cast<std::uint64_t>(v[1]), std::bit_cast<std::uint64_t>(v[2])};
}

// A hash of a run of 64-bit words, for keys made of bits.
template <std::size_t N>
std::size_t hash_words(const std::array<std::uint64_t, N>& words) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (std::uint64_t b : words) h = (h ^ b) * 0xbf58476d1ce4e5b9ull;
  return static_cast<std::size_t>(h ^ (h >> 31));
}

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const { return hash_words(k.bits); }
};

}  // namespace deflect
