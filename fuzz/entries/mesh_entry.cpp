// Mesh files through import_mesh, the path a scene's {"type": "mesh"} takes.
// Assimp picks its reader by the file name's extension, so the extension is
// chosen from the input's first bytes (each format's usual start); anything
// unrecognised goes in as OBJ, the format with the least structure.
#include <algorithm>
#include <cstring>
#include <string_view>

#include "mesh/mesh_import.h"
#include "scratch.h"

namespace deflect::fuzz {
namespace {

bool starts_with(Input data, std::string_view magic) {
  return data.size() >= magic.size() && std::memcmp(data.data(), magic.data(), magic.size()) == 0;
}

const char* extension_for(Input data) {
  if (starts_with(data, "ply")) return ".ply";
  if (starts_with(data, "OFF") || starts_with(data, "NOFF") || starts_with(data, "COFF")) return ".off";
  if (starts_with(data, "solid")) return ".stl";
  if (starts_with(data, "glTF")) return ".glb";
  if (starts_with(data, "{")) return ".gltf";
  if (starts_with(data, "<")) return ".dae";
  // Binary STL: an 80-byte header, a triangle count, 50 bytes per triangle.
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (84 + std::uint64_t{n} * 50 == data.size()) return ".stl";
  }
  return ".obj";
}

}  // namespace

Outcome mesh(Input data) {
  const std::string name = std::string("input") + extension_for(data);
  const auto file = write_scratch(scratch_folder("mesh"), name, data);
  try {
    (void)import_mesh(file);
    return Outcome::Accepted;
  } catch (const MeshImportError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
