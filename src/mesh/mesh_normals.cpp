#include "mesh/mesh_normals.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <unordered_map>

#include "mesh/position_key.h"

namespace deflect {
namespace {

// Interior angle of the triangle at corner k, the weight of its face normal there.
double corner_angle(const TriangleMesh& m, const std::array<std::uint32_t, 3>& tri, int k) {
  const Vec3& p = m.positions[tri[k]];
  const Vec3 a = normalize(m.positions[tri[(k + 1) % 3]] - p);
  const Vec3 b = normalize(m.positions[tri[(k + 2) % 3]] - p);
  return std::acos(std::clamp(dot(a, b), -1.0, 1.0));
}

}  // namespace

bool normalize_normals(TriangleMesh& mesh) {
  if (mesh.normals.size() != mesh.positions.size()) return false;
  for (Vec3& n : mesh.normals) {
    const double l = length(n);
    if (!(l > 0) || !std::isfinite(l)) return false;
    n = n / l;
  }
  return true;
}

void shade_flat(TriangleMesh& mesh, const std::vector<char>& flat) {
  TriangleMesh out;
  out.textures = mesh.textures;
  out.triangles.reserve(mesh.triangles.size());
  constexpr std::uint32_t kUnset = ~std::uint32_t{0};
  std::vector<std::uint32_t> kept(mesh.positions.size(), kUnset);
  const auto copy = [&](std::uint32_t v, const Vec3& normal) {
    out.positions.push_back(mesh.positions[v]);
    out.normals.push_back(normal);
    if (mesh.has_colors()) out.colors.push_back(mesh.colors[v]);
    if (mesh.has_textures()) out.texcoords.push_back(mesh.texcoords[v]);
    return static_cast<std::uint32_t>(out.positions.size() - 1);
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    std::array<std::uint32_t, 3> next{};
    if (flat[t]) {
      const Vec3 n = normalize(cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                                     mesh.positions[tri[2]] - mesh.positions[tri[0]]));
      for (int k = 0; k < 3; ++k) next[k] = copy(tri[k], n);
    } else {
      for (int k = 0; k < 3; ++k) {
        if (kept[tri[k]] == kUnset) kept[tri[k]] = copy(tri[k], mesh.normals[tri[k]]);
        next[k] = kept[tri[k]];
      }
    }
    out.triangles.push_back(next);
  }
  mesh = std::move(out);
}

void generate_normals(TriangleMesh& mesh, double crease_degrees) {
  const std::size_t nt = mesh.triangles.size();
  std::vector<Vec3> face(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    face[t] = normalize(cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                              mesh.positions[tri[2]] - mesh.positions[tri[0]]));
  }
  // Corners grouped by the position they sit at.
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> group_of;
  std::vector<std::uint32_t> corner_group(nt * 3);
  for (std::size_t c = 0; c < nt * 3; ++c) {
    const auto [it, inserted] =
        group_of.try_emplace(PositionKey::of(mesh.positions[mesh.triangles[c / 3][c % 3]]),
                             static_cast<std::uint32_t>(group_of.size()));
    corner_group[c] = it->second;
  }
  std::vector<std::uint32_t> start(group_of.size() + 1, 0), members(nt * 3);
  for (std::uint32_t g : corner_group) ++start[g + 1];
  for (std::size_t g = 0; g < group_of.size(); ++g) start[g + 1] += start[g];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c < nt * 3; ++c) members[fill[corner_group[c]]++] = static_cast<std::uint32_t>(c);

  // With a hair of slack (7e-5 degrees): faces at exactly the crease angle
  // (a hexagonal nut's 60 degrees) have normals rounded from float positions,
  // whose dot products scatter around cos 60; they all count as within it,
  // rather than some edges smooth and others sharp.
  const double cos_crease = std::cos(crease_degrees * std::numbers::pi / 180.0) - 1e-6;
  TriangleMesh out;
  out.triangles.resize(nt);
  out.textures = mesh.textures;
  // Corners at one position with bit-identical normals, one colour and one
  // place on one texture share a
  // vertex: the same faces summed in the same order give the same bits.
  std::map<std::tuple<std::uint32_t, std::array<double, 3>, std::array<std::uint64_t, 3>, std::array<std::uint64_t, 3>>,
           std::uint32_t>
      vertex_of;
  // Each corner's weight once, and each normal once per position and face
  // normal: a corner's normal depends on nothing else. The sum over a
  // position's corners is quadratic in how many meet there; a fan of 20,000
  // triangles around one vertex took 11 s when every corner summed anew.
  std::vector<double> weight(nt * 3);
  for (std::size_t c = 0; c < nt * 3; ++c) weight[c] = corner_angle(mesh, mesh.triangles[c / 3], static_cast<int>(c % 3));
  // Keyed by the face normal's bits: a degenerate face's NaN must not compare equal to everything.
  std::map<std::pair<std::uint32_t, std::array<std::uint64_t, 3>>, Vec3> normal_for;
  for (std::size_t c = 0; c < nt * 3; ++c) {
    const std::size_t t = c / 3;
    const std::uint32_t g = corner_group[c];
    const std::array<std::uint64_t, 3> bits = bits_of(face[t]);
    const auto [known, fresh] = normal_for.try_emplace({g, bits});
    Vec3& n = known->second;
    if (fresh) {
      for (std::uint32_t k = start[g]; k < start[g + 1]; ++k) {
        const std::uint32_t other = members[k];
        const Vec3& f = face[other / 3];
        if (dot(f, face[t]) >= cos_crease) n += f * weight[other];
      }
      n = length(n) > 0 ? normalize(n) : face[t];
      if (!(length(n) > 0)) n = Vec3{{0, 0, 1}};  // a degenerate face alone at its position
    }
    const std::uint32_t corner = mesh.triangles[t][c % 3];
    const Vec3 color = mesh.has_colors() ? mesh.colors[corner] : TriangleMesh::kNoColor;
    const Vec3 texcoord = mesh.has_textures() ? mesh.texcoords[corner] : TriangleMesh::kNoColor;
    // kNoColor's NaN matches itself
    const auto [it, inserted] = vertex_of.try_emplace({g, n.v, bits_of(color), bits_of(texcoord)},
                                                      static_cast<std::uint32_t>(out.positions.size()));
    if (inserted) {
      out.positions.push_back(mesh.positions[corner]);
      out.normals.push_back(n);
      if (mesh.has_colors()) out.colors.push_back(color);
      if (mesh.has_textures()) out.texcoords.push_back(texcoord);
    }
    out.triangles[t][c % 3] = it->second;
  }
  mesh = std::move(out);
}

}  // namespace deflect
