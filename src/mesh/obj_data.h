#pragma once
// The faces of an OBJ file, checked before assimp reads it. assimp 5.2.5
// passes over a face line without corners ("f" alone, assimp-testmodels'
// invalid/malformed2.obj) and over a corner whose normal or texture index
// names no "vn" or "vt" line (the normal is quietly made up); only a stray
// vertex index is refused. So every face must have corners, and each corner
// "v", "v/vt", "v//vn" or "v/vt/vn" must name lines the file has (negative
// indices count back from the line, as OBJ defines them).
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace deflect {

// Throws MeshImportError naming the file and the line. Files whose name
// does not end in .obj are left alone (assimp tells OBJ by the extension).
// Returns the material libraries the file names ("mtllib"), beside it:
// the whole rest of each line, and each of its words.
std::vector<std::filesystem::path> check_obj_data(const std::filesystem::path& file);

// What the material libraries that exist among `libraries` define: the names
// of their materials ("newmtl") that give a diffuse colour ("Kd"), and
// whether any library was found at all. assimp gives every other material
// its own 0.6 grey, which no file asked for.
struct MtlColors {
  std::set<std::string> with_kd;
  bool any_library = false;
};
MtlColors read_mtl_colors(const std::vector<std::filesystem::path>& libraries);

}  // namespace deflect
