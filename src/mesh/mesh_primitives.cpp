#include "mesh/mesh_primitives.h"

#include <cmath>
#include <unordered_map>

namespace deflect {

TriangleMesh icosphere(const Vec3& center, double radius, int levels) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> unit = {{{-1, g, 0}}, {{1, g, 0}}, {{-1, -g, 0}}, {{1, -g, 0}}, {{0, -1, g}}, {{0, 1, g}},
                            {{0, -1, -g}}, {{0, 1, -g}}, {{g, 0, -1}}, {{g, 0, 1}}, {{-g, 0, -1}}, {{-g, 0, 1}}};
  for (Vec3& p : unit) p = normalize(p);
  std::vector<std::array<std::uint32_t, 3>> tris = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, inserted] = mid.try_emplace(key, static_cast<std::uint32_t>(unit.size()));
      if (inserted) unit.push_back(normalize(unit[a] + unit[b]));
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& [a, b, c] : tris) {
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({ab, b, bc});
      next.push_back({ca, bc, c});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  TriangleMesh m;
  for (const Vec3& u : unit) {
    m.positions.push_back(center + u * radius);
    m.normals.push_back(u);
  }
  m.triangles = std::move(tris);
  return m;
}

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      // The face where coordinate `axis` is lo or hi, spanned by the other two axes
      // in the order that makes its winding face outwards.
      const int u = side ? (axis + 1) % 3 : (axis + 2) % 3, v = side ? (axis + 2) % 3 : (axis + 1) % 3;
      Vec3 normal{};
      normal[axis] = side ? 1.0 : -1.0;
      const auto base = static_cast<std::uint32_t>(m.positions.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p;
          p[axis] = side ? hi[axis] : lo[axis];
          // Exact end values, so the faces meeting at an edge share its positions bit for bit.
          p[u] = i == n ? hi[u] : lo[u] + (hi[u] - lo[u]) * i / n;
          p[v] = j == n ? hi[v] : lo[v] + (hi[v] - lo[v]) * j / n;
          m.positions.push_back(p);
          m.normals.push_back(normal);
        }
      const auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
  return m;
}

}  // namespace deflect
