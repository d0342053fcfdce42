#pragma once
// The scene-file side of meshes: {"type": "mesh", "file": ..., "transform":
// {...}, "subdivide": n} -> a MeshShape (docs/meshes.md has the format).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/shape.h"
#include "scene/json/json_reader.h"

namespace deflect {

// Reads the mesh keys of the object `r` reads ("type", "file", "transform",
// "subdivide"); the caller reads "material" and "name" and calls finish().
// "file" resolves against `base_dir` (the scene file's folder) unless absolute.
// The file's material colours stay on the mesh unless the object's
// "material" names a "color", which then wins everywhere.
// Throws InputError naming the scene location and the mesh file.
// The mesh, subdivided, must fit in `max_memory` bytes (kMeshBytesPer*).
// A texture that cannot be read adds a line to `warnings` and is left off.
// The mesh file and its textures' files are added to `inputs`.
ShapePtr read_mesh_object(ObjectReader& r, const std::filesystem::path& base_dir, std::uint64_t max_memory,
                          std::vector<std::string>* warnings = nullptr,
                          std::vector<std::filesystem::path>* inputs = nullptr);

// What a mesh costs once loaded: our double positions and normals plus
// Embree's float copy per vertex, a colour and texture coordinates where the
// file gives them (each 24 bytes a vertex), and the textures' texels;
// indices plus Embree's BVH (about 64 bytes a triangle for its build) per triangle.
inline constexpr double kMeshBytesPerVertex = 2 * 24 + 16;
inline constexpr double kMeshBytesPerColor = 24;
inline constexpr double kMeshBytesPerTriangle = 12 + 64;

}  // namespace deflect
