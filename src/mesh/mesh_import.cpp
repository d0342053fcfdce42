#include "mesh/mesh_import.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/ascii_lower.h"
#include "core/printable.h"
#include "mesh/collada_data.h"
#include "mesh/gltf_data.h"
#include "mesh/join_vertices.h"
#include "mesh/large_stack.h"
#include "mesh/mesh_file_guard.h"
#include "mesh/mesh_normals.h"
#include "mesh/material_textures.h"
#include "mesh/obj_data.h"
#include "mesh/polygon_triangulate.h"
#include "mesh/uri_io_system.h"
#include "mesh/obj_vertex_colors.h"
#include "mesh/text_encoding.h"

namespace deflect {
namespace {

std::string lower_extension(const std::filesystem::path& file) {
  return ascii_lower(file.extension().string());
}

// The formats the meshes issue names, which the guards here check and the
// mesh fuzz target feeds to assimp. assimp has many more readers, but some
// crash or loop on a damaged file (Half-Life MDL and OpenGEX on a truncated
// one, found by black-box fuzzing), and a renderer fed files from everywhere
// must not: the others are refused by name.
constexpr std::array<std::string_view, 7> kMeshFormats = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb", ".dae"};

void check_mesh_format(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (std::find(kMeshFormats.begin(), kMeshFormats.end(), ext) != kMeshFormats.end()) return;
  throw MeshImportError(fmt::format(
      "mesh file '{}': {} is not a mesh format deflect reads; it reads OBJ, PLY, STL, OFF, glTF (.gltf, .glb) and "
      "Collada (.dae): convert the model to one of them (Blender or MeshLab can)",
      file.string(), ext.empty() ? std::string("a name without an extension") : "'" + printable(ext) + "'"));
}

// The colour a file gives a material, or nothing when assimp invented the
// material (it always adds one, with a grey or white diffuse, to files that name none).
// For OBJ, `mtl` says which materials a library defines with a Kd: assimp
// gives the others (missing library, missing material, no Kd) a 0.6 grey.
std::optional<Vec3> file_color(const aiMaterial& material, const std::string& ext, const MtlColors* mtl) {
  if (ext == ".stl" || ext == ".off" || ext == ".ply") return std::nullopt;  // no materials in these formats
  aiString name;
  material.Get(AI_MATKEY_NAME, name);
  const std::string n = name.C_Str();
  if (mtl && !mtl->with_kd.count(n)) return std::nullopt;
  // glTF materials need no name: there an unnamed one is the file's own.
  const bool gltf = ext == ".gltf" || ext == ".glb";
  if ((n.empty() && !gltf) || n == AI_DEFAULT_MATERIAL_NAME) return std::nullopt;
  aiColor4D c;
  // A glTF material of the specular-glossiness extension has its colour as
  // the diffuse factor; assimp gives it the default white base colour too.
  float glossiness = 0;
  const bool specular_glossiness = gltf && material.Get(AI_MATKEY_GLOSSINESS_FACTOR, glossiness) == AI_SUCCESS;
  if (!(specular_glossiness && aiGetMaterialColor(&material, AI_MATKEY_COLOR_DIFFUSE, &c) == AI_SUCCESS) &&
      aiGetMaterialColor(&material, AI_MATKEY_BASE_COLOR, &c) != AI_SUCCESS &&
      aiGetMaterialColor(&material, AI_MATKEY_COLOR_DIFFUSE, &c) != AI_SUCCESS)
    return std::nullopt;
  const Vec3 color{{c.r, c.g, c.b}};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(color[i]) || color[i] < 0) return std::nullopt;
  return color;
}

// Why a file that gave no triangles has none, told from what its reader
// found before any post-processing (which drops points and lines, and fails
// on what it leaves empty with messages like "No meshes remaining"):
// "no meshes, only 5 lights", "only lines", ... Nothing when the reader
// itself fails or found polygons: then the failure is something else.
std::optional<std::string> why_no_triangles(const std::string& name) {
  Assimp::Importer importer;
  importer.SetIOHandler(new UriDecodingIoSystem(name));  // the importer owns it
  // Collada and others make a stand-in mesh of the skeleton for files without
  // meshes (and flag the scene incomplete); without it the count is the file's.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(name, 0);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!scene) return std::nullopt;
  if (scene->mNumMeshes == 0) {
    std::vector<std::string> parts;
    const auto count = [&](unsigned n, const char* one, const char* many) {
      if (n > 0) parts.push_back(fmt::format("{} {}", n, n == 1 ? one : many));
    };
    count(scene->mNumCameras, "camera", "cameras");
    count(scene->mNumLights, "light", "lights");
    count(scene->mNumAnimations, "animation", "animations");
    if (parts.empty()) return "assimp found no meshes in it";
    std::string list = parts[0];
    for (std::size_t k = 1; k < parts.size(); ++k) list += (k + 1 == parts.size() ? " and " : ", ") + parts[k];
    return "no meshes, only " + list;
  }
  bool points = false, lines = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    if (mesh.mNumFaces == 0 && mesh.mNumVertices > 0) points = true;  // vertices without faces: a point cloud
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const unsigned n = mesh.mFaces[f].mNumIndices;
      if (n >= 3) return std::nullopt;  // it has polygons
      (n == 2 ? lines : points) = true;
    }
  }
  if (points && lines) return "only points and lines";
  if (lines) return "only lines";
  if (points) return "only points";
  return std::nullopt;
}

// Whether a polygon of the file, as read, has a corner with a non-finite
// coordinate. Points and lines do not count: a point cloud is refused for
// holding no surface, whatever its points are.
bool has_non_finite_vertex(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;
      for (unsigned c = 0; c < face.mNumIndices; ++c) {
        if (face.mIndices[c] >= mesh.mNumVertices) continue;  // left to assimp's validation
        const aiVector3D& p = mesh.mVertices[face.mIndices[c]];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return true;
      }
    }
  }
  return false;
}

bool has_vertex_colors(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m)
    if (scene.mMeshes[m]->HasVertexColors(0)) return true;
  return false;
}

std::string non_finite_vertex_message(const std::string& name) {
  return fmt::format("mesh file '{}' has a vertex with non-finite coordinates (or beyond 3.4e38, which assimp reads "
                     "in single precision)",
                     name);
}

std::string empty_mesh_message(const std::string& name, const std::optional<std::string>& why) {
  return why ? fmt::format("mesh file '{}' holds no triangles (an empty mesh: {})", name, *why)
             : fmt::format("mesh file '{}' holds no triangles (an empty mesh)", name);
}

// Appends the colours of `in`'s vertices to mesh.colors (TriangleMesh::colors):
// its vertex colours (when `vertex_colors` allows them) times its material's,
// as glTF defines COLOR_0, else its material's colour, else none. The list is
// made at the first colour, with no colour for the vertices before.
void append_colors(TriangleMesh& mesh, const aiMesh& in, const std::optional<Vec3>& material, bool vertex_colors,
                   const std::string& name) {
  const bool own = vertex_colors && in.HasVertexColors(0);
  if (!own && !material && !mesh.has_colors()) return;
  if (!mesh.has_colors()) mesh.colors.assign(mesh.positions.size(), TriangleMesh::kNoColor);
  if (!own) {
    mesh.colors.insert(mesh.colors.end(), in.mNumVertices, material.value_or(TriangleMesh::kNoColor));
    return;
  }
  const Vec3 scale = material.value_or(Vec3{{1, 1, 1}});
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    const aiColor4D& c = in.mColors[0][v];
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
      throw MeshImportError(fmt::format("mesh file '{}' has a vertex colour that is not a finite number", name));
    mesh.colors.push_back(
        Vec3{{std::max(0.0, double{c.r}) * scale[0], std::max(0.0, double{c.g}) * scale[1], std::max(0.0, double{c.b}) * scale[2]}});
  }
}

// OFF colours are integers 0..255 or floats 0..1 (Geomview's rule, by how the
// numbers are written); assimp passes either on as they are. Whole numbers
// only, one of them above 1, can only be the integer form.
void scale_byte_colors(TriangleMesh& mesh) {
  bool whole = mesh.has_colors(), above_one = false;
  for (const Vec3& c : mesh.colors) {
    if (!TriangleMesh::is_color(c)) continue;
    for (int k = 0; k < 3; ++k) {
      whole = whole && c[k] == std::floor(c[k]) && c[k] <= 255;
      above_one = above_one || c[k] > 1;
    }
  }
  if (!whole || !above_one) return;
  for (Vec3& c : mesh.colors)
    if (TriangleMesh::is_color(c)) c = c / 255.0;
}

// Appends `in`'s texture coordinates to mesh.texcoords (TriangleMesh::texcoords),
// on `use`'s texture (MaterialTextures::for_mesh: `in` has its UV set), or none;
// the list is made at the first texture.
void append_texcoords(TriangleMesh& mesh, const aiMesh& in, std::optional<MaterialTextures::Use> use) {
  if (!use && !mesh.has_textures()) return;
  if (!mesh.has_textures()) mesh.texcoords.assign(mesh.positions.size(), TriangleMesh::kNoColor);
  if (!use) {
    mesh.texcoords.insert(mesh.texcoords.end(), in.mNumVertices, TriangleMesh::kNoColor);
    return;
  }
  const auto index = static_cast<double>(use->texture);
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    const aiVector3D& uv = in.mTextureCoords[use->uv_set][v];
    // A non-finite coordinate takes no texture there rather than a texel at random.
    mesh.texcoords.push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? Vec3{{uv.x, uv.y, index}}
                                                                        : TriangleMesh::kNoColor);
  }
}

}  // namespace

MeshImportError stray_vertex_error(const std::filesystem::path& file, unsigned long long face, double index,
                                   unsigned long long vertices) {
  return MeshImportError(fmt::format("mesh file '{}': face {} refers to vertex {}, but the file has {} vertices{}",
                                     file.string(), face, index, vertices,
                                     vertices > 0 ? fmt::format(" (0 to {})", vertices - 1) : ""));
}

namespace {

TriangleMesh import_here(const std::filesystem::path& file, const MeshImportOptions& options) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw MeshImportError(fmt::format("mesh file '{}' does not exist", name));
  if (!std::filesystem::is_regular_file(file, ec))
    throw MeshImportError(fmt::format("mesh file '{}' is not a regular file", name));
  check_mesh_format(file);

  const std::string ext = lower_extension(file);
  check_text_encoding(file);
  check_declared_counts(file);
  check_collada_data(file);
  const std::vector<std::filesystem::path> libraries = check_obj_data(file);
  if (options.files_read) options.files_read->insert(options.files_read->end(), libraries.begin(), libraries.end());
  std::optional<MtlColors> mtl;
  if (ext == ".obj") {
    mtl = read_mtl_colors(libraries);
    if (!libraries.empty() && !mtl->any_library && options.warnings)
      options.warnings->push_back(fmt::format("the material library '{}' of mesh file '{}' is missing; its materials' "
                                              "colours are left off",
                                              printable(libraries.front().filename().string()), name));
  }
  const std::optional<std::size_t> gltf_materials = check_gltf_data(file);

  Assimp::Importer importer;
  importer.SetIOHandler(new UriDecodingIoSystem(name));  // the importer owns it
  // Points and lines are not surfaces. Degenerate triangles are dropped below,
  // by area alone: assimp's FindDegenerates would also drop every triangle
  // under 1e-6 in area unless told otherwise, which in a file in metres is any
  // triangle with sides of a millimetre or two.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                              aiProcess_PreTransformVertices | aiProcess_SortByPType |
                              aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  bool colors_skip_join = false;  // the file has vertex colours, so assimp's join is skipped
  try {
    // Read first, post-process after the check of the file's own vertices:
    // JoinIdenticalVertices merges a vertex with a NaN coordinate into a
    // finite one, and its triangles then vanish as degenerate, without a word.
    scene = importer.ReadFile(name, 0);
    if (scene && has_non_finite_vertex(*scene))
      throw MeshImportError(non_finite_vertex_message(name));
    // assimp 5.2's JoinIdenticalVertices ignores vertex colours: it merged
    // two triangles' corners of different colours into one. Files with them
    // skip it, and join_identical_vertices does the same with colours.
    colors_skip_join = scene && ext != ".stl" && has_vertex_colors(*scene);
    // The importer owns the scene and post-processing edits it in place anyway.
    if (scene) cut_concave_polygons(const_cast<aiScene&>(*scene));
    if (scene)
      scene = importer.ApplyPostProcessing(colors_skip_join ? kSteps & ~aiProcess_JoinIdenticalVertices : kSteps);
  } catch (const MeshImportError&) {
    throw;
  } catch (const std::exception& e) {  // assimp normally catches its own, but not always bad_alloc
    throw MeshImportError(fmt::format("cannot read mesh file '{}': {}", name, e.what()));
  }
  // A file without triangles fails in post-processing with assimp's words
  // ("No meshes remaining", "Validation failed: Mesh contains no faces"), or
  // comes back flagged incomplete (no meshes); say what it holds instead.
  if (!scene) {
    const std::string error = importer.GetErrorString();
    if (const auto why = why_no_triangles(name)) throw MeshImportError(empty_mesh_message(name, why));
    throw MeshImportError(fmt::format("cannot read mesh file '{}': {}", name, error));
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) {
    if (const auto why = why_no_triangles(name)) throw MeshImportError(empty_mesh_message(name, why));
    throw MeshImportError(fmt::format("cannot read mesh file '{}': the file is incomplete", name));
  }

  const bool trust_normals = ext != ".stl";  // STL stores one normal per facet, not per vertex
  // glTF 2.0 (section 3.7.2.1): a primitive without normals is shaded flat, whatever its
  // neighbours have. Its vertices hold a zero normal until shade_flat gives its corners theirs.
  const bool gltf = ext == ".gltf" || ext == ".glb";
  std::vector<char> flat_triangles;  // glTF only: per triangle, whether its primitive has no normals
  TriangleMesh mesh;
  bool all_normals = true, any_normals = false;
  // Not STL's: its facet attribute words are no colours assimp decodes
  // faithfully (it turns "use the object's colour" into black). OBJ's only
  // when every vertex has one.
  const bool vertex_colors = colors_skip_join && (ext != ".obj" || obj_colors_every_vertex(file));
  std::size_t flat = 0;  // triangles dropped for having no area
  MaterialTextures textures(*scene, file, options.max_memory, options.warnings, options.files_read);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    if (!(in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    // Not assimp's own default material, which it appends to a glTF file's.
    const bool own_material =
        in.mMaterialIndex < scene->mNumMaterials && !(gltf_materials && in.mMaterialIndex >= *gltf_materials);
    const std::optional<Vec3> material =
        own_material ? file_color(*scene->mMaterials[in.mMaterialIndex], ext, mtl ? &*mtl : nullptr) : std::nullopt;
    append_colors(mesh, in, material, vertex_colors, name);
    append_texcoords(mesh, in, own_material ? textures.for_mesh(in, mesh) : std::nullopt);
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const aiVector3D& p = in.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw MeshImportError(non_finite_vertex_message(name));
      mesh.positions.push_back(Vec3{{p.x, p.y, p.z}});
      if (in.HasNormals()) mesh.normals.push_back(Vec3{{in.mNormals[v].x, in.mNormals[v].y, in.mNormals[v].z}});
      else if (gltf) mesh.normals.push_back(Vec3{});
    }
    all_normals = all_normals && in.HasNormals();
    any_normals = any_normals || in.HasNormals();
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const std::array<std::uint32_t, 3> t{base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]};
      // A triangle of no area at all (corners at one position or on one line)
      // is no surface: nothing can hit it. Small ones stay, however small.
      const Vec3& a = mesh.positions[t[0]];
      if (cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a) == Vec3{}) {
        ++flat;
        continue;
      }
      mesh.triangles.push_back(t);
      if (gltf) flat_triangles.push_back(!in.HasNormals());
    }
  }
  if (mesh.triangles.empty()) {
    if (flat == 0) throw MeshImportError(empty_mesh_message(name, why_no_triangles(name)));
    throw MeshImportError(empty_mesh_message(name, flat == 1 ? "its one triangle has no area (its corners lie on one line)"
                                                             : "all its triangles have no area (their corners lie on one line)"));
  }

  if (ext == ".off") scale_byte_colors(mesh);
  if (gltf && any_normals && !all_normals) shade_flat(mesh, flat_triangles);
  const bool file_normals = trust_normals && (all_normals || (gltf && any_normals));
  if (!(file_normals && normalize_normals(mesh))) {
    mesh.normals.clear();
    // which merges corners only where their normals and colours agree; 0 degrees: flat
    generate_normals(mesh, gltf && !any_normals ? 0.0 : kCreaseAngleDegrees);
  } else if (colors_skip_join) {
    join_identical_vertices(mesh);
  }
  return mesh;
}

}  // namespace

TriangleMesh import_mesh(const std::filesystem::path& file, const MeshImportOptions& options) {
  TriangleMesh mesh;
  run_on_large_stack([&] { mesh = import_here(file, options); });
  return mesh;
}

}  // namespace deflect
