#pragma once
// Merging vertices that agree bit for bit in position, normal and colour:
// what assimp's JoinIdenticalVertices does, except that assimp 5.2 ignores
// vertex colours and so merges corners of different colours. The importer
// runs this instead of assimp's step for files with vertex colours.
#include "mesh/triangle_mesh.h"

namespace deflect {

// Keeps the first of each set of identical vertices, in order, and points the
// triangles at it. Triangles are unchanged otherwise.
void join_identical_vertices(TriangleMesh& mesh);

}  // namespace deflect
