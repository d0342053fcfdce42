#pragma once
// Exact coordinates as a hash key. Files (and our own midpoints) repeat a
// position bit for bit wherever they mean the same point, even when they keep
// separate vertices there (for distinct normals along a crease).
#include <array>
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

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 0xbf58476d1ce4e5b9ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

}  // namespace deflect
