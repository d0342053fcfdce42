#pragma once
// A triangle mesh as plain data in double precision: what the importer
// produces, what the transform and subdivision edit, what the Embree shape
// traces and what the baker deforms. Every vertex has a unit normal (the
// importer generates them where the file has none), so shading never needs
// to guess.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "core/vec.h"
#include "geometry/bounds.h"

namespace deflect {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // one per position, unit length
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // Per vertex, the colour the file gives the surface there: the vertex's own
  // colour (PLY red/green/blue, glTF COLOR_0, OBJ "v x y z r g b"), times its
  // material's (diffuse, glTF: base) where it has both; or kNoColor (NaN)
  // where neither gives one, and the object's material colour shows. Empty
  // when no vertex has one. The importer keeps each material's vertices
  // apart, so a triangle never mixes colour and no colour.
  static constexpr Vec3 kNoColor{{std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  std::vector<Vec3> colors;

  std::size_t triangle_count() const { return triangles.size(); }
  bool has_colors() const { return !colors.empty(); }
  static bool is_color(const Vec3& c) { return !std::isnan(c[0]); }
  // The colour of triangle t at barycentrics (u, v) (Embree's: they weight
  // the second and third corners), if the file gives one there.
  std::optional<Vec3> color_at(std::size_t t, double u, double v) const {
    if (!has_colors()) return std::nullopt;
    const auto& [a, b, c] = triangles[t];
    if (!is_color(colors[a]) || !is_color(colors[b]) || !is_color(colors[c])) return std::nullopt;
    return colors[a] * (1 - u - v) + colors[b] * u + colors[c] * v;
  }
  // The colour of a vertex made halfway between two (an edge's midpoint):
  // their mean, which keeps a material's one colour and kNoColor alike.
  static Vec3 midpoint_color(const Vec3& a, const Vec3& b) { return (a + b) * 0.5; }
  void add_midpoint_color(std::uint32_t a, std::uint32_t b) {
    if (has_colors()) colors.push_back(midpoint_color(colors[a], colors[b]));
  }
  void drop_colors() { colors = {}; }  // and their memory

  Bounds bounds() const {
    Bounds b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
  }
};

}  // namespace deflect
