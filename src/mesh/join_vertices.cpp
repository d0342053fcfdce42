#include "mesh/join_vertices.h"

#include <array>
#include <cstdint>
#include <unordered_map>

#include "mesh/position_key.h"

namespace deflect {
namespace {

using VertexKey = std::array<std::uint64_t, 12>;  // position, normal, colour and texture coordinates, as bits

struct VertexHash {
  std::size_t operator()(const VertexKey& k) const { return hash_words(k); }
};

}  // namespace

void join_identical_vertices(TriangleMesh& mesh) {
  const bool colors = mesh.has_colors(), textures = mesh.has_textures();
  std::unordered_map<VertexKey, std::uint32_t, VertexHash> first;
  first.reserve(mesh.positions.size());
  std::vector<std::uint32_t> target(mesh.positions.size());
  std::size_t kept = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const std::array<std::uint64_t, 3> p = bits_of(mesh.positions[v]), n = bits_of(mesh.normals[v]),
                                        c = colors ? bits_of(mesh.colors[v]) : std::array<std::uint64_t, 3>{},
                                        x = textures ? bits_of(mesh.texcoords[v]) : std::array<std::uint64_t, 3>{};
    const VertexKey key{p[0], p[1], p[2], n[0], n[1], n[2], c[0], c[1], c[2], x[0], x[1], x[2]};
    const auto [it, fresh] = first.try_emplace(key, static_cast<std::uint32_t>(kept));
    if (fresh) {
      mesh.positions[kept] = mesh.positions[v];
      mesh.normals[kept] = mesh.normals[v];
      if (colors) mesh.colors[kept] = mesh.colors[v];
      if (textures) mesh.texcoords[kept] = mesh.texcoords[v];
      ++kept;
    }
    target[v] = it->second;
  }
  mesh.positions.resize(kept);
  mesh.normals.resize(kept);
  if (colors) mesh.colors.resize(kept);
  if (textures) mesh.texcoords.resize(kept);
  for (auto& t : mesh.triangles)
    for (std::uint32_t& c : t) c = target[c];
}

}  // namespace deflect
