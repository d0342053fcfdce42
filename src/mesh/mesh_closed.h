#pragma once
// Whether a triangle mesh bounds a solid: every edge, with vertices taken as
// their positions (files keep separate vertices along creases and seams), is
// shared by an even number of triangles. Only then does "inside" (ray-crossing
// parity) mean anything, which voxelizing a mesh needs.
#include <cstddef>

#include "mesh/triangle_mesh.h"

namespace deflect {

// Edges used by an odd number of triangles (an open mesh's border), degenerate
// triangles left out: 0 for a closed mesh.
std::size_t open_edge_count(const TriangleMesh& mesh);

}  // namespace deflect
