#pragma once
// Polygon meshes from files, through assimp: OBJ, PLY, STL, OFF, glTF/GLB,
// Collada and the other formats assimp reads. The whole file becomes one
// triangle mesh: node transforms are applied (instances duplicated), polygons
// triangulated, points and lines dropped.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace deflect {

// Thrown for a file that cannot be read, is broken, or holds no triangles.
// The message names the file.
class MeshImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "face K refers to vertex I, but the file has V vertices (0 to V - 1)", for
// the checks of a file's data before assimp reads it (K counts from 1).
MeshImportError stray_vertex_error(const std::filesystem::path& file, unsigned long long face, double index,
                                   unsigned long long vertices);

// Normals: the file's own where it has vertex normals (STL's are facet
// normals, so STL files count as having none); otherwise generated with
// generate_normals (mesh_normals.h). Colours (TriangleMesh::colors): vertex
// colours, and each material's diffuse (glTF: base) colour on the triangles
// it covers, except for materials assimp made up (formats without
// materials, files naming none). Textures (TriangleMesh::textures): each
// material's colour texture (glTF: base colour; others: diffuse), from a
// file beside the mesh or embedded in it, on the UV set the material names.
struct MeshImportOptions {
  std::uint64_t max_memory = UINT64_MAX;  // for the textures' texels
  // A texture that cannot be read is left off (the material's colour shows)
  // with a line here, "texture 'x.png' of mesh file 'm.obj' ...".
  std::vector<std::string>* warnings = nullptr;
  // Each file read besides the mesh (an OBJ's material libraries, texture files) is added.
  std::vector<std::filesystem::path>* files_read = nullptr;
};
TriangleMesh import_mesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

}  // namespace deflect
