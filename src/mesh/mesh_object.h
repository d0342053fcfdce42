#pragma once
// The scene-file side of meshes: {"type": "mesh", "file": ..., "transform":
// {...}, "subdivide": n} -> a MeshShape (docs/meshes.md has the format).
#include <filesystem>
#include <optional>

#include "geometry/shape.h"
#include "scene/json/json_reader.h"

namespace deflect {

struct MeshObject {
  ShapePtr shape;
  std::optional<Vec3> file_color;  // the file's base colour; the scene's material colour wins
};

// Reads the mesh keys of the object `r` reads ("type", "file", "transform",
// "subdivide"); the caller reads "material" and "name" and calls finish().
// "file" resolves against `base_dir` (the scene file's folder) unless absolute.
// Throws InputError naming the scene location and the mesh file.
MeshObject read_mesh_object(ObjectReader& r, const std::filesystem::path& base_dir);

// The most triangles a mesh may have after subdivision.
inline constexpr std::size_t kMaxMeshTriangles = 64'000'000;

}  // namespace deflect
