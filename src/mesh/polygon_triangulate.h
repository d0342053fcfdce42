#pragma once
// Concave polygons, cut into triangles before assimp's Triangulate step sees
// them. assimp 5.2.5 cuts some concave polygons of five or more corners
// wrongly: an L of six corners, listed counter-clockwise from a convex
// corner, came out with a triangle across its notch (listed from the reflex
// corner, or the other way round, it came out right). Convex polygons and
// quads are left to assimp, whose cuts of them are right and which every
// file has always been read with.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/vec.h"

struct aiScene;

namespace deflect {

// Ear clipping in the plane of the polygon (Newell's normal): the corners'
// triangles, as indices into `corners`, or nothing when the polygon is
// convex (assimp's to cut), has fewer than 5 corners or more than 4096, has
// edges that cross, or cannot be clipped (degenerate): those are left to assimp.
std::optional<std::vector<std::array<std::uint32_t, 3>>> triangulate_concave(const std::vector<Vec3>& corners);

// Replaces, in every mesh of `scene`, each concave face of 5 or more corners
// by its triangles (triangulate_concave), before post-processing.
void cut_concave_polygons(aiScene& scene);

}  // namespace deflect
