#pragma once
// Vertex normals for meshes whose file has none (or has broken ones).
#include "mesh/triangle_mesh.h"

namespace deflect {

// Faces meeting at less than this angle are shaded as one smooth surface.
// 60 degrees keeps a cube's edges sharp and makes a tessellated sphere look round.
inline constexpr double kCreaseAngleDegrees = 60.0;

// Replaces mesh.normals: every triangle corner gets the angle-weighted average
// of the normals of the faces around its position (matched by coordinates, so
// files that split vertices along texture seams still smooth across them)
// whose normals lie within the crease angle of its own face's. Corners at one
// position that end up with different normals get vertices of their own.
void generate_normals(TriangleMesh& mesh, double crease_degrees = kCreaseAngleDegrees);

// Gives each corner of the triangles marked in `flat` a vertex of its own
// with the triangle's face normal (glTF's rule for a primitive without
// normals); the other triangles keep their vertices and normals. Vertices no
// triangle uses are dropped.
void shade_flat(TriangleMesh& mesh, const std::vector<char>& flat);

// Whether every normal is finite and non-zero (then they are normalised in place).
bool normalize_normals(TriangleMesh& mesh);

}  // namespace deflect
