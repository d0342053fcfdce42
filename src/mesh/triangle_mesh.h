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
#include <memory>
#include <optional>
#include <vector>

#include "core/vec.h"
#include "geometry/bounds.h"
#include "mesh/mesh_texture.h"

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
  // Per vertex, where a texture lies on it: (u, v, index into `textures`),
  // u and v as assimp gives them (v up: v = 0 is the image's bottom row), or
  // kNoColor where its material has no texture. Empty when none has one.
  // The texture's colour multiplies the vertex's colour (or stands alone).
  std::vector<Vec3> texcoords;
  std::vector<std::shared_ptr<const Texture>> textures;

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
  bool has_textures() const { return !texcoords.empty(); }
  // The texture triangle t lies on (the same at every corner), as an index into `textures`.
  std::optional<std::size_t> texture_of(std::size_t t) const {
    if (!has_textures()) return std::nullopt;
    const auto& [a, b, c] = triangles[t];
    const Vec3 &ta = texcoords[a], &tb = texcoords[b], &tc = texcoords[c];
    if (!is_color(ta) || !is_color(tb) || !is_color(tc) || ta[2] != tb[2] || ta[2] != tc[2]) return std::nullopt;
    return static_cast<std::size_t>(ta[2]);
  }
  // The texture's colour on triangle t at barycentrics (u, v), if one lies there.
  std::optional<Vec3> texel_at(std::size_t t, double u, double v) const {
    const std::optional<std::size_t> texture = texture_of(t);
    if (!texture) return std::nullopt;
    const auto& [a, b, c] = triangles[t];
    const Vec3 at = texcoords[a] * (1 - u - v) + texcoords[b] * u + texcoords[c] * v;
    return textures[*texture]->sample(at[0], at[1]);
  }
  // What the file shows at (t, u, v): its colour times its texture, either
  // alone, or nothing (the object's material colour shows).
  std::optional<Vec3> surface_color(std::size_t t, double u, double v) const {
    const std::optional<Vec3> color = color_at(t, u, v), texel = texel_at(t, u, v);
    if (color && texel) return hadamard(*color, *texel);
    return texel ? texel : color;
  }

  // The colour (or texture coordinates) of a vertex made halfway between two
  // (an edge's midpoint): their mean, which keeps a material's one colour,
  // its texture's index and kNoColor alike.
  static Vec3 midpoint_color(const Vec3& a, const Vec3& b) { return (a + b) * 0.5; }
  // Gives the vertex just appended at the midpoint of a and b its colour and texture coordinates.
  void add_midpoint_attributes(std::uint32_t a, std::uint32_t b) {
    if (has_colors()) colors.push_back(midpoint_color(colors[a], colors[b]));
    if (has_textures()) texcoords.push_back(midpoint_color(texcoords[a], texcoords[b]));
  }
  // The file's colours and textures, and their memory.
  void drop_colors() {
    colors = {};
    texcoords = {};
    textures = {};
  }

  Bounds bounds() const {
    Bounds b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
  }
};

}  // namespace deflect
