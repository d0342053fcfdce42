#pragma once
// Where a mesh sits in the scene. The convention, exactly (docs/meshes.md):
//
//   p_scene = translate + Rz(rz) * Ry(ry) * Rx(rx) * (scale ∘ p_file)
//
// that is: scale each axis (a number scales all three alike), then rotate by
// Euler angles in degrees about the fixed x axis, then y, then z (right-handed:
// a positive angle turns y towards z about x, z towards x about y, x towards y
// about z), then translate. Normals take the inverse transpose, R * (n / scale),
// renormalised, so they stay perpendicular to the surface under uneven scaling.
#include "core/vec.h"
#include "mesh/triangle_mesh.h"

namespace deflect {

struct MeshTransform {
  Vec3 scale{{1, 1, 1}};  // every component non-zero
  Vec3 rotate_degrees{};
  Vec3 translate{};

  Mat3 rotation() const;  // Rz * Ry * Rx
  Vec3 point(const Vec3& p) const;
  Vec3 normal(const Vec3& n) const;
};

// Moves the mesh into the scene in place.
void apply_transform(TriangleMesh& mesh, const MeshTransform& transform);

}  // namespace deflect
