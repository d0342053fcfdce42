#pragma once
// A triangle mesh as plain data in double precision: what the importer
// produces, what the transform and subdivision edit, what the Embree shape
// traces and what the baker deforms. Every vertex has a unit normal (the
// importer generates them where the file has none), so shading never needs
// to guess.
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
  std::optional<Vec3> base_color;  // the file's diffuse / base colour, when it has one

  std::size_t triangle_count() const { return triangles.size(); }

  Bounds bounds() const {
    Bounds b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
  }
};

}  // namespace deflect
