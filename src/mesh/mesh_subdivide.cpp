#include "mesh/mesh_subdivide.h"

#include <unordered_map>

namespace deflect {

void subdivide_midpoint(TriangleMesh& mesh, int levels) {
  for (int level = 0; level < levels; ++level) {
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint_of;
    midpoint_of.reserve(mesh.triangles.size() * 2);
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, inserted] = midpoint_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
      if (inserted) {
        mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]) * 0.5);
        const Vec3 n = normalize(mesh.normals[a] + mesh.normals[b]);
        mesh.normals.push_back(length(n) > 0 ? n : mesh.normals[a]);  // opposite normals: keep one
        mesh.add_midpoint_attributes(a, b);
      }
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> out;
    out.reserve(mesh.triangles.size() * 4);
    for (const auto& [a, b, c] : mesh.triangles) {
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      out.push_back({a, ab, ca});
      out.push_back({ab, b, bc});
      out.push_back({ca, bc, c});
      out.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(out);
  }
}

}  // namespace deflect
