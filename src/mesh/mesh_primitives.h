#pragma once
// Meshes made in code, for tests and benchmarks: they need known geometry
// (an exact sphere radius, flat faces) and any size without shipping files.
#include "mesh/triangle_mesh.h"

namespace deflect {

// An icosahedron subdivided `levels` times, projected onto the sphere: 20 * 4^levels
// triangles, closed, vertices shared, normals radial.
TriangleMesh icosphere(const Vec3& center, double radius, int levels);

// The box [lo, hi] with each face an n x n grid of quads (2 triangles each):
// 12 n^2 triangles, flat normals, so its edges keep separate vertices per face.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi, int n);

}  // namespace deflect
