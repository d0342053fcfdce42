#include "mesh/bake_scene.h"

#include <fmt/format.h>

#include <algorithm>

#include "mesh/mesh_shape.h"

namespace deflect {

namespace {

// budget * part / whole in double, where a budget near SIZE_MAX rounds up to
// 2^64: converting that back would be undefined (it gave 0, so no refinement).
std::size_t share_of(std::size_t budget, std::size_t part, std::size_t whole) {
  const double share = static_cast<double>(budget) * (static_cast<double>(part) / static_cast<double>(whole));
  return share >= static_cast<double>(budget) ? budget : static_cast<std::size_t>(share);
}

}  // namespace

std::vector<NamedMesh> bake_scene(const Scene& scene, std::size_t max_triangles, SceneBakeStats* stats) {
  std::vector<std::size_t> objects;  // indices into scene.objects of the meshes
  std::vector<const TriangleMesh*> meshes;
  std::size_t total = 0;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (const auto* shape = dynamic_cast<const MeshShape*>(scene.objects[k].shape.get())) {
      objects.push_back(k);
      meshes.push_back(&shape->mesh());
      total += shape->mesh().triangle_count();
    }
  BakeSettings settings;
  settings.tolerance = scene.flattening_tolerance();
  settings.eye = scene.camera.position;
  const std::size_t n = meshes.size();
  std::vector<TriangleMesh> baked(n);
  std::vector<BakeStats> baked_stats(n);
  std::vector<std::size_t> budget(n);
  const auto bake = [&](std::size_t i) {
    settings.max_triangles = budget[i];
    baked_stats[i] = {};
    baked[i] = bake_mesh(*meshes[i], scene.field, settings, &baked_stats[i]);
  };
  // First every mesh gets a share of the budget in proportion to its size (at
  // least its own triangles). Need does not follow size (a two-triangle floor
  // under a chain needs thousands), so then what the meshes left unused goes
  // to those that ran out, in proportion to what they made, and those it lets
  // take their next pass are baked again; a few rounds, each keeping the total
  // within max_triangles.
  for (std::size_t i = 0; i < n; ++i) {
    budget[i] = std::max(meshes[i]->triangle_count(), share_of(max_triangles, meshes[i]->triangle_count(), total));
    bake(i);
  }
  for (int round = 0; round < 4; ++round) {
    std::size_t used = 0, short_made = 0;
    for (std::size_t i = 0; i < n; ++i) {
      used += baked[i].triangle_count();
      if (baked_stats[i].wanted_triangles > 0) short_made += baked[i].triangle_count();
    }
    if (used >= max_triangles || short_made == 0) break;
    const std::size_t left = max_triangles - used;
    bool grew = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (baked_stats[i].wanted_triangles == 0) continue;  // done, or stopped by the pass limit
      const std::size_t made = baked[i].triangle_count();
      const std::size_t more = made + share_of(left, made, short_made);
      if (more < baked_stats[i].wanted_triangles) continue;  // still short of its next pass: the same mesh again
      budget[i] = more;
      bake(i);
      grew = true;
    }
    if (!grew) break;
  }
  SceneBakeStats local;
  std::vector<NamedMesh> out;
  for (std::size_t i = 0; i < n; ++i) {
    const SceneObject& object = scene.objects[objects[i]];
    // Named by its place in the file (/objects/K), volumes counted.
    out.push_back({fmt::format("object_{}", object.index), std::move(baked[i]), object.material.color});
    ++local.meshes;
    local.input_triangles += baked_stats[i].input_triangles;
    local.output_triangles += baked_stats[i].output_triangles;
    local.budget_reached = local.budget_reached || baked_stats[i].budget_reached;
  }
  if (stats) *stats = local;
  return out;
}

}  // namespace deflect
