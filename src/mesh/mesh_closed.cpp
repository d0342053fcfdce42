#include "mesh/mesh_closed.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mesh/position_key.h"

namespace deflect {

std::size_t open_edge_count(const TriangleMesh& mesh) {
  // One id per distinct position.
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> ids;
  ids.reserve(mesh.positions.size());
  std::vector<std::uint32_t> id(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    id[v] = ids.emplace(PositionKey::of(mesh.positions[v]), static_cast<std::uint32_t>(ids.size())).first->second;
  // Each edge, its smaller id first, flips a bit per triangle that uses it.
  struct EdgeHash {
    std::size_t operator()(std::uint64_t e) const { return static_cast<std::size_t>((e ^ (e >> 29)) * 0xbf58476d1ce4e5b9ull); }
  };
  std::unordered_map<std::uint64_t, bool, EdgeHash> odd;
  odd.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles) {
    const std::uint32_t a = id[t[0]], b = id[t[1]], c = id[t[2]];
    if (a == b || b == c || a == c) continue;
    for (auto [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      if (p > q) std::swap(p, q);
      const std::uint64_t e = (static_cast<std::uint64_t>(p) << 32) | q;
      auto [it, fresh] = odd.emplace(e, true);
      if (!fresh) it->second = !it->second;
    }
  }
  return static_cast<std::size_t>(std::count_if(odd.begin(), odd.end(), [](const auto& e) { return e.second; }));
}

}  // namespace deflect
