#include "mesh/mesh_import.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <map>
#include <system_error>

#include "mesh/mesh_file_guard.h"
#include "mesh/mesh_normals.h"

namespace deflect {
namespace {

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The colour a file gives a material, or nothing when assimp invented the
// material (it always adds one, with a grey or white diffuse, to files that name none).
std::optional<Vec3> file_color(const aiMaterial& material, const std::string& ext) {
  if (ext == ".stl" || ext == ".off" || ext == ".ply") return std::nullopt;  // no materials in these formats
  aiString name;
  material.Get(AI_MATKEY_NAME, name);
  const std::string n = name.C_Str();
  if (n.empty() || n == AI_DEFAULT_MATERIAL_NAME) return std::nullopt;
  aiColor4D c;
  if (aiGetMaterialColor(&material, AI_MATKEY_BASE_COLOR, &c) != AI_SUCCESS &&
      aiGetMaterialColor(&material, AI_MATKEY_COLOR_DIFFUSE, &c) != AI_SUCCESS)
    return std::nullopt;
  const Vec3 color{{c.r, c.g, c.b}};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(color[i]) || color[i] < 0) return std::nullopt;
  return color;
}

}  // namespace

TriangleMesh import_mesh(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw MeshImportError(fmt::format("mesh file '{}' does not exist", name));
  if (!std::filesystem::is_regular_file(file, ec))
    throw MeshImportError(fmt::format("mesh file '{}' is not a regular file", name));

  const std::string ext = lower_extension(file);
  check_declared_counts(file);

  Assimp::Importer importer;
  // Points and lines are not surfaces; degenerate triangles collapse to them and go too.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                              aiProcess_PreTransformVertices | aiProcess_SortByPType |
                              aiProcess_FindDegenerates | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(name, kSteps);
  } catch (const std::exception& e) {  // assimp normally catches its own, but not always bad_alloc
    throw MeshImportError(fmt::format("cannot read mesh file '{}': {}", name, e.what()));
  }
  if (!scene) throw MeshImportError(fmt::format("cannot read mesh file '{}': {}", name, importer.GetErrorString()));
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw MeshImportError(fmt::format("cannot read mesh file '{}': the file is incomplete", name));

  const bool trust_normals = ext != ".stl";  // STL stores one normal per facet, not per vertex
  TriangleMesh mesh;
  bool all_normals = true;
  std::map<unsigned, std::size_t> triangles_per_material;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    if (!(in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const aiVector3D& p = in.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw MeshImportError(fmt::format("mesh file '{}' has a vertex with non-finite coordinates", name));
      mesh.positions.push_back(Vec3{{p.x, p.y, p.z}});
      if (in.HasNormals()) mesh.normals.push_back(Vec3{{in.mNormals[v].x, in.mNormals[v].y, in.mNormals[v].z}});
    }
    all_normals = all_normals && in.HasNormals();
    std::size_t count = 0;
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      ++count;
    }
    triangles_per_material[in.mMaterialIndex] += count;
  }
  if (mesh.triangles.empty())
    throw MeshImportError(fmt::format("mesh file '{}' holds no triangles (an empty mesh)", name));

  if (!(trust_normals && all_normals && normalize_normals(mesh))) {
    mesh.normals.clear();
    generate_normals(mesh);
  }
  const auto most = std::max_element(triangles_per_material.begin(), triangles_per_material.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  if (most->first < scene->mNumMaterials) mesh.base_color = file_color(*scene->mMaterials[most->first], ext);
  return mesh;
}

}  // namespace deflect
