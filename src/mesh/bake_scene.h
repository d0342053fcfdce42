#pragma once
// `deflect bake`: every mesh of a scene, baked at the scene's tolerance.
#include <vector>

#include "mesh/bake.h"
#include "mesh/mesh_writer.h"
#include "render/scene.h"

namespace deflect {

struct SceneBakeStats {
  std::size_t meshes = 0;
  std::size_t input_triangles = 0;
  std::size_t output_triangles = 0;
  bool budget_reached = false;
};

// The tolerance is the renderer's (Scene::flattening_tolerance): the scene's
// "tolerance" if given, else an eighth of a pixel's footprint, evaluated at
// each edge's distance from the camera for a perspective camera. The budget is
// shared among the meshes in proportion to their triangle counts, and what
// some leave unused goes to those that ran out. Objects that are not meshes
// are skipped; no meshes at all gives an empty list.
std::vector<NamedMesh> bake_scene(const Scene& scene, std::size_t max_triangles, SceneBakeStats* stats = nullptr);

}  // namespace deflect
