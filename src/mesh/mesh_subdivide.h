#pragma once
// The scene key "subdivide": n. Each level splits every triangle into four at
// its edge midpoints. The surface keeps its shape exactly (midpoints stay on the
// flat triangles); only the triangle count grows, by 4^n. It exists to make
// large meshes from small shipped models for tests and benchmarks.
#include "mesh/triangle_mesh.h"

namespace deflect {

// Midpoints are shared by the two triangles of an edge, so no cracks open;
// their normals are the normalised mean of the edge's end normals.
void subdivide_midpoint(TriangleMesh& mesh, int levels);

}  // namespace deflect
