#include "mesh/mesh_object.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mesh/mesh_import.h"
#include "mesh/mesh_shape.h"
#include "mesh/mesh_size_estimate.h"
#include "mesh/mesh_subdivide.h"
#include "mesh/mesh_transform.h"
#include "scene/json/input_error.h"
#include "scene/memory_limit.h"

namespace deflect {
namespace {

// "scale": a number (uniform) or a 3-vector; no component may be zero.
Vec3 read_scale(ObjectReader& t) {
  Vec3 scale{{1, 1, 1}};
  if (const nlohmann::json* value = t.find("scale")) {
    scale = value->is_number() ? splat<3>(t.number("scale", 1.0)) : read_vec3(t.document(), t.pointer("scale"));
    for (int i = 0; i < 3; ++i)
      if (!(scale[i] != 0)) t.fail("scale", "must not be zero (in any component)");
  }
  return scale;
}

MeshTransform read_transform(ObjectReader& r) {
  MeshTransform transform;
  if (!r.has("transform")) return transform;
  ObjectReader t(r.document(), r.pointer("transform"));
  transform.translate = t.vec3("translate", transform.translate);
  transform.rotate_degrees = t.vec3("rotate", transform.rotate_degrees);
  transform.scale = read_scale(t);
  t.finish();
  return transform;
}

// Each midpoint subdivision (growth 4^n in all) makes 4 triangles of one and,
// in a closed mesh, about 3 new vertices per 2 old triangles.
double subdivided_bytes(double triangles, double vertices, double growth, double bytes_per_vertex) {
  const double made = triangles * growth;
  return made * kMeshBytesPerTriangle + (vertices + 1.5 * made) * bytes_per_vertex;
}

// Before assimp reads the file: its reader holds the whole file and allocates
// what the file declares, long before the mesh is ours to measure.
void check_file_size(ObjectReader& r, const std::filesystem::path& path, int subdivide, double growth,
                     std::uint64_t max_memory) {
  const MeshSizeEstimate estimate = estimate_mesh_size(path);
  const double bytes = std::max(static_cast<double>(estimate.file_bytes),
                                subdivided_bytes(static_cast<double>(estimate.triangles),
                                                 static_cast<double>(estimate.vertices), growth, kMeshBytesPerVertex));
  const std::string what = estimate.triangles > 0
                               ? fmt::format("mesh file '{}' ({} faces{})", path.string(), estimate.triangles,
                                             subdivide > 0 ? fmt::format(", subdivided {} times", subdivide) : "")
                               : fmt::format("mesh file '{}' ({} bytes)", path.string(), estimate.file_bytes);
  if (const std::string excess = memory_excess(bytes, max_memory, what); !excess.empty())
    r.fail(subdivide > 0 && estimate.triangles > 0 ? "subdivide" : "file", excess);
}

}  // namespace

ShapePtr read_mesh_object(ObjectReader& r, const std::filesystem::path& base_dir, std::uint64_t max_memory,
                          std::vector<std::string>* warnings, std::vector<std::filesystem::path>* inputs) {
  (void)r.required_string("type");
  const std::string file = r.required_string("file");
  if (file.empty()) r.fail("file", "must name a mesh file");
  const std::filesystem::path path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file)
                                                                               : base_dir / file;
  const MeshTransform transform = read_transform(r);
  const int subdivide = r.integer("subdivide", 0);
  if (subdivide < 0 || subdivide > 10) r.fail("subdivide", "must lie in 0..10");

  const double growth = std::pow(4.0, subdivide);
  TriangleMesh mesh;
  std::vector<std::string> texture_warnings;
  try {
    check_file_size(r, path, subdivide, growth, max_memory);
    if (inputs) inputs->push_back(path);
    mesh = import_mesh(path, {max_memory, &texture_warnings, inputs});
  } catch (const MeshImportError& e) {
    r.fail("file", e.what());
  }
  // The scene's colour wins over the file's: theirs are not kept at all.
  if (const nlohmann::json* material = r.find("material"); material && material->is_object() && material->contains("color"))
    mesh.drop_colors();
  // The mesh as subdivided, bounded before subdividing.
  const auto bytes_for = [&](bool with_textures) {
    double texels = 0;
    if (with_textures)
      for (const auto& t : mesh.textures) texels += static_cast<double>(t->bytes());
    const double per_vertex = kMeshBytesPerVertex + (mesh.has_colors() ? kMeshBytesPerColor : 0.0) +
                              (with_textures && mesh.has_textures() ? kMeshBytesPerColor : 0.0);  // texture coordinates
    return subdivided_bytes(static_cast<double>(mesh.triangle_count()), static_cast<double>(mesh.positions.size()),
                            growth, per_vertex) +
           texels;
  };
  const std::string what =
      subdivide == 0 ? fmt::format("mesh '{}' ({} triangles)", path.string(), mesh.triangle_count())
                     : fmt::format("mesh '{}' ({} triangles, subdivided {} times)", path.string(),
                                   mesh.triangle_count(), subdivide);
  if (const std::string excess = memory_excess(bytes_for(false), max_memory, what); !excess.empty())
    r.fail(subdivide == 0 ? "file" : "subdivide", excess);
  // Textures are what a tight limit leaves off first, as an unreadable one is.
  if (const std::string excess = memory_excess(bytes_for(true), max_memory, what + " with its textures");
      !excess.empty() && !mesh.textures.empty()) {
    texture_warnings.push_back(fmt::format("the textures of mesh file '{}' are left off ({}); its materials' colours "
                                           "show",
                                           path.string(), excess));
    mesh.texcoords = {};
    mesh.textures = {};
  }
  if (warnings)
    for (const std::string& w : texture_warnings)
      warnings->push_back(fmt::format("{}: warning: {}/file: {}", r.loc("file").str(), r.path(), w));
  subdivide_midpoint(mesh, subdivide);
  apply_transform(mesh, transform);
  // The ray offsets have absolute parts (1e-9 to 1e-5 world units) and Embree
  // holds the vertices as floats: a mesh scaled far below unit size would
  // render wrongly, and below about 1e-17 not at all, without a word.
  constexpr double kSmallest = 1e-9;
  const Bounds box = mesh.bounds();
  if (const double span = length(box.hi - box.lo); span < kSmallest)
    r.fail(r.has("transform") ? "transform" : "file",
           fmt::format("after the transform the mesh spans only {:g} world units; deflect traces meshes of {:g} "
                       "units or more: scale it up",
                       span, kSmallest));
  try {
    return std::make_unique<MeshShape>(std::move(mesh));
  } catch (const std::exception& e) {
    r.fail("file", fmt::format("mesh file '{}': {}", path.string(), e.what()));
  }
}

}  // namespace deflect
