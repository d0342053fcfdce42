#include "mesh/join_vertices.h"

#include <array>
#include <bit>
#include <cstdint>
#include <unordered_map>

namespace deflect {
namespace {

using VertexKey = std::array<std::uint64_t, 9>;  // position, normal and colour, as bits

struct VertexHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint64_t b : k) h = (h ^ b) * 0xbf58476d1ce4e5b9ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

}  // namespace

void join_identical_vertices(TriangleMesh& mesh) {
  const bool colors = mesh.has_colors();
  std::unordered_map<VertexKey, std::uint32_t, VertexHash> first;
  first.reserve(mesh.positions.size());
  std::vector<std::uint32_t> target(mesh.positions.size());
  std::size_t kept = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    VertexKey key{};
    for (int i = 0; i < 3; ++i) {
      key[i] = std::bit_cast<std::uint64_t>(mesh.positions[v][i]);
      key[3 + i] = std::bit_cast<std::uint64_t>(mesh.normals[v][i]);
      key[6 + i] = colors ? std::bit_cast<std::uint64_t>(mesh.colors[v][i]) : 0;
    }
    const auto [it, fresh] = first.try_emplace(key, static_cast<std::uint32_t>(kept));
    if (fresh) {
      mesh.positions[kept] = mesh.positions[v];
      mesh.normals[kept] = mesh.normals[v];
      if (colors) mesh.colors[kept] = mesh.colors[v];
      ++kept;
    }
    target[v] = it->second;
  }
  mesh.positions.resize(kept);
  mesh.normals.resize(kept);
  if (colors) mesh.colors.resize(kept);
  for (auto& t : mesh.triangles)
    for (std::uint32_t& c : t) c = target[c];
}

}  // namespace deflect
