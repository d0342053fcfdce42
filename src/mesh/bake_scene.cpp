#include "mesh/bake_scene.h"

#include <fmt/format.h>

#include <algorithm>

#include "mesh/mesh_shape.h"

namespace deflect {

std::vector<NamedMesh> bake_scene(const Scene& scene, std::size_t max_triangles, SceneBakeStats* stats) {
  std::vector<std::pair<std::size_t, const MeshShape*>> meshes;
  std::size_t total = 0;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (const auto* mesh = dynamic_cast<const MeshShape*>(scene.objects[k].shape.get())) {
      meshes.emplace_back(k, mesh);
      total += mesh->mesh().triangle_count();
    }
  SceneBakeStats local;
  std::vector<NamedMesh> out;
  for (const auto& [k, shape] : meshes) {
    const TriangleMesh& mesh = shape->mesh();
    BakeSettings settings;
    settings.tolerance = scene.flattening_tolerance();
    settings.eye = scene.camera.position;
    // In double, where a budget near SIZE_MAX rounds up to 2^64: converting
    // that back would be undefined (it gave 0, so no refinement at all).
    const double share = static_cast<double>(mesh.triangle_count()) / static_cast<double>(total);
    const double budget = share * static_cast<double>(max_triangles);
    const std::size_t shared =
        budget >= static_cast<double>(max_triangles) ? max_triangles : static_cast<std::size_t>(budget);
    settings.max_triangles = std::max(mesh.triangle_count(), shared);
    BakeStats s;
    // Named by its place in the file (/objects/K), volumes counted.
    out.push_back({fmt::format("object_{}", scene.objects[k].index), bake_mesh(mesh, scene.field, settings, &s),
                   scene.objects[k].material.color});
    ++local.meshes;
    local.input_triangles += s.input_triangles;
    local.output_triangles += s.output_triangles;
    local.budget_reached = local.budget_reached || s.budget_reached;
  }
  if (stats) *stats = local;
  return out;
}

}  // namespace deflect
