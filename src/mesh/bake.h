#pragma once
// Baking a deformation into a mesh: the viewer sees an object O as T_all^-1(O)
// (docs/deflectors.md), so the baked mesh is T_all^-1 applied to the mesh,
// refined where T_all^-1 bends its flat triangles by more than the tolerance.
//
// Refinement runs in passes. In a pass every edge is split or kept by a rule
// that looks only at its two end points (bake_error.h), so the two triangles
// sharing an edge always agree and no crack or T-junction opens; a triangle
// that needs splitting inside (a small field reaching its middle) marks all
// three of its edges, which its neighbours then see as well. Marks are closed
// as in Rivara's longest-edge bisection: a triangle with any marked edge also
// marks its longest, and is cut first through the longest edge's midpoint,
// then through the other marked edges' (1 -> 2, 3 or 4 triangles). Cutting
// the longest edge first keeps triangles from degenerating into slivers, so
// the refinement ends. Passes repeat until nothing is marked; a pass that
// would exceed the triangle budget is not applied, so the result is always
// crack-free.
#include <cstddef>

#include "core/deflector_field.h"
#include "core/tolerance.h"
#include "mesh/triangle_mesh.h"

namespace deflect {

struct BakeSettings {
  Tolerance tolerance;  // allowed distance from the true deformed surface, as the renderer's
  Vec3 eye{};           // tolerance.at() is evaluated at the distance from here (the camera)
  std::size_t max_triangles = 4'000'000;
};

struct BakeStats {
  std::size_t input_triangles = 0;
  std::size_t output_triangles = 0;
  int passes = 0;
  bool budget_reached = false;  // stopped early (budget, or 64 passes): the tolerance may not hold everywhere
  // When the budget stopped it: the triangles the pass it refused would have made.
  std::size_t wanted_triangles = 0;
};

// Positions: T_all^-1 of the refined mesh. Normals: the refined normal n (in
// the undeformed mesh) carried to the baked point p' by J(p')^T n, normalised,
// exactly as the renderer shades a deflected hit, so the two match.
TriangleMesh bake_mesh(const TriangleMesh& mesh, const DeflectorField& field, const BakeSettings& settings,
                       BakeStats* stats = nullptr);

}  // namespace deflect
