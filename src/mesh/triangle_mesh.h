#pragma once
// A triangle mesh as plain data in double precision: what the importer
// produces, what the transform and subdivision edit, what the Embree shape
// traces and what the baker deforms. Every vertex has a unit normal (the
// importer generates them where the file has none), so shading never needs
// to guess. Colours come from the file's materials, one per material.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/vec.h"
#include "geometry/bounds.h"

namespace deflect {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // one per position, unit length
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // The file's material colours (diffuse, glTF: base), and for each vertex
  // the index of its material's colour, or kNoColor where the material gives
  // none. The three corners of a triangle share one material: the importer
  // keeps each material's vertices apart, and a vertex made on an edge takes
  // its ends' colour. Both empty when the file gives no colour at all.
  static constexpr std::uint32_t kNoColor = 0xffffffffu;
  std::vector<Vec3> colors;
  std::vector<std::uint32_t> vertex_color;

  std::size_t triangle_count() const { return triangles.size(); }
  bool has_colors() const { return !colors.empty(); }
  // The colour of triangle t, if its material gives one.
  std::optional<Vec3> triangle_color(std::size_t t) const {
    if (!has_colors()) return std::nullopt;
    const std::uint32_t c = vertex_color[triangles[t][0]];
    if (c == kNoColor) return std::nullopt;
    return colors[c];
  }
  // A vertex made from vertex `from` (a midpoint, a copy) takes its colour.
  void inherit_color(std::uint32_t from) {
    if (has_colors()) vertex_color.push_back(vertex_color[from]);
  }
  void drop_colors() {
    colors.clear();
    vertex_color.clear();
  }

  Bounds bounds() const {
    Bounds b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
  }
};

}  // namespace deflect
